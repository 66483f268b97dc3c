//! The expression language's properties (tests/common/expr_props.rs, shared with the
//! fuzz target `expr`) on random expression trees and on arbitrary text: Display round
//! trip, dual orders and the engine agree, f64 equals the duals' value where they use the
//! same operations, derivatives equal central differences where smooth; parse errors
//! name a column inside the text; nothing panics or overflows the stack.

#[path = "common/expr_props.rs"]
mod expr_props;

use proptest::prelude::*;

/// Source text of a random expression tree over x, x_dot, t, a.
fn tree() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        (0.05f64..4.0).prop_map(|v| format!("{v}")),
        (0u32..200).prop_map(|v| v.to_string()),
        prop_oneof![Just("x"), Just("x_dot"), Just("t"), Just("a")].prop_map(String::from),
    ];
    leaf.prop_recursive(6, 48, 2, |inner| {
        prop_oneof![
            (
                inner.clone(),
                prop_oneof![Just('+'), Just('-'), Just('*'), Just('/')],
                inner.clone()
            )
                .prop_map(|(a, o, b)| format!("({a} {o} {b})")),
            inner.clone().prop_map(|a| format!("-{a}")),
            (
                prop_oneof![
                    Just("sqrt"),
                    Just("sin"),
                    Just("cos"),
                    Just("tan"),
                    Just("exp"),
                    Just("ln"),
                    Just("abs")
                ],
                inner.clone()
            )
                .prop_map(|(f, a)| format!("{f}({a})")),
            (inner.clone(), -3i32..6).prop_map(|(a, n)| format!("({a})^{n}")),
            (
                inner.clone(),
                prop_oneof![Just("0.5"), Just("1.5"), Just("2.5")]
            )
                .prop_map(|(a, n)| format!("({a})^{n}")),
            (inner.clone(), inner).prop_map(|(a, b)| format!("abs({a})^({b})")),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Random trees: every property holds.
    #[test]
    fn random_trees_keep_every_property(src in tree()) {
        prop_assert!(expr_props::check(&src).is_ok(), "{src}: {:?}", expr_props::check(&src));
    }

    /// Arbitrary text and text built from the language's own tokens: errors name a
    /// column in the text, and whatever parses keeps every property.
    #[test]
    fn arbitrary_text_keeps_every_property(src in "\\PC{0,40}") {
        prop_assert!(expr_props::check(&src).is_ok(), "{src:?}: {:?}", expr_props::check(&src));
    }

    #[test]
    fn token_soup_keeps_every_property(
        toks in proptest::collection::vec(
            prop_oneof![
                Just("x"), Just("x_dot"), Just("t"), Just("a"), Just("y"), Just("2"), Just("0.5"),
                Just("1e3"), Just("1e999"), Just("+"), Just("-"), Just("*"), Just("/"), Just("^"),
                Just("("), Just(")"), Just("sqrt("), Just("exp("), Just("ln("), Just("abs("),
                Just("tan("), Just("<"), Just(" "), Just("$"),
            ],
            0..30,
        )
    ) {
        let src = toks.concat();
        prop_assert!(expr_props::check(&src).is_ok(), "{src:?}: {:?}", expr_props::check(&src));
    }
}

/// The properties are not vacuous: a tree that parses is checked at every state (a wrong
/// derivative would be caught), and known sources pass.
#[test]
fn known_sources_pass() {
    for src in [
        "0.5*a*x_dot^2 - a*9.8*x",
        "sqrt(abs(x)) + ln(exp(1)) + sin(x)/cos(x) - tan(x) + x^0.5 + abs(x)^x_dot",
        "--x + +x_dot * t",
        "x_dot^46342/(46342*46341)",
        "(x^3 - x*x*x)*1e20",
        "exp(1000*x)",
        "1/(x - 0.3)",
    ] {
        assert_eq!(expr_props::check(src), Ok(()), "{src}");
    }
}
