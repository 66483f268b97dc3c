#![no_main]
//! The expression language on arbitrary text: parse against x, x_dot, t, a; for what
//! parses, the Display round trip, f64 against the duals' value, dual orders and the
//! engine's Hessian against the tree, derivatives against central differences where
//! smooth (the properties of crates/cascade/tests/common/expr_props.rs, shared with the
//! proptest suite). A violated property panics; so would a stack overflow (deep input is
//! bounded by the parser's limits).
use libfuzzer_sys::fuzz_target;

#[path = "../../crates/cascade/tests/common/expr_props.rs"]
mod expr_props;

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(violation) = expr_props::check(src) {
        let shown: String = src.chars().take(200).collect();
        panic!("{shown:?}: {violation}");
    }
});
