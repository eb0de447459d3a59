#![no_main]
//! `.sings` reader on arbitrary text, with and without a vertex bound; what it accepts
//! formats and reads back unchanged.

use metrosy_rosy::io::{format_sings, parse_sings};

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    for bound in [None, Some(42)] {
        match parse_sings(&text, bound) {
            Ok(sings) => {
                if let Some(n) = bound {
                    assert!(sings.singularities.iter().all(|(v, _)| v.index() < n));
                }
                let again = parse_sings(&format_sings(sings.n, &sings.singularities), bound)
                    .unwrap_or_else(|e| panic!("written .sings reads back: {e}"));
                assert_eq!(again, sings);
            }
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
});
