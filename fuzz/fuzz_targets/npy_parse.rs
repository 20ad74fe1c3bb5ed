//! Fuzz the `.npy` reader (`scanray::npy::parse_npy`): any bytes parse or fail with one
//! line, never panic. A parsed array holds exactly as many values as its shape says, and
//! the file is exactly as long as its header implies (no short data, no trailing bytes).
#![no_main]

use libfuzzer_sys::fuzz_target;
use scanray::npy::{parse_npy, parse_npy_header};

fuzz_target!(|data: &[u8]| {
    let header = parse_npy_header(data);
    match parse_npy(data) {
        Ok(a) => {
            assert_eq!(Some(a.values.len() as u64), a.header.elements());
            assert_eq!(a.header.file_bytes(), data.len() as u128);
            assert_eq!(header.as_ref(), Ok(&a.header));
        }
        Err(e) => {
            assert!(!e.to_string().contains('\n'), "multi-line error: {e:?}");
            if let Ok(h) = header {
                assert_ne!(h.file_bytes(), data.len() as u128, "{e}");
            }
        }
    }
});
