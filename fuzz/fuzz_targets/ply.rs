#![no_main]
//! PLY reader (ascii and both binary encodings, sniffed from the header) on arbitrary bytes.
libfuzzer_sys::fuzz_target!(|data: &[u8]| metrosy_fuzz::mesh_reader(data, metrosy_mesh::io::Format::PlyAscii));
