#![no_main]
//! OFF reader on arbitrary bytes.
libfuzzer_sys::fuzz_target!(|data: &[u8]| metrosy_fuzz::mesh_reader(data, metrosy_mesh::io::Format::Off));
