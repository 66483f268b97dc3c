#![no_main]
//! The flights CSV reader on arbitrary bytes (issue 11, item 12): `fly_csv` never panics
//! or hangs; an error names its line and column; a success writes one record per data
//! row with six finite numbers appended. The properties are the proptest ones
//! (`crates/cascade/tests/common/csv_props.rs`). The first byte picks the model and the
//! chunk size (so chunk boundaries fall inside the input too).
use cascade::flight::{Ideal, LinearDrag, QuadraticDrag};
use libfuzzer_sys::fuzz_target;

#[path = "../../crates/cascade/tests/common/csv_props.rs"]
mod csv_props;
use csv_props::check_csv;

fuzz_target!(|data: &[u8]| {
    let Some((&sel, input)) = data.split_first() else {
        return;
    };
    let chunk = 1 + (sel as usize >> 2);
    let r = match sel % 3 {
        0 => check_csv(input, &Ideal::new(9.80665).unwrap(), chunk, None),
        1 => check_csv(input, &LinearDrag::new(9.80665, 0.3).unwrap(), chunk, None),
        _ => check_csv(
            input,
            &QuadraticDrag::new(9.80665, 0.01).unwrap(),
            chunk,
            None,
        ),
    };
    if let Err(e) = r {
        panic!("{e}");
    }
});
