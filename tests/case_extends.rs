//! A case that `extends` another is its base with its own keys over it.

use saltus::case::Case;
use std::path::Path;

fn load(name: &str) -> Case {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    Case::load(&root.join("cases").join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn an_extending_case_is_its_base_with_its_own_keys() {
    let base = load("saltation_loglaw_hex_t2.toml");
    let child = load("saltation_loglaw_hex_t1.toml");
    assert_eq!(child.name, "saltation_loglaw_hex_t1");
    assert_eq!(child.fluid.friction_velocity, Some(0.02238));
    assert_eq!(child.output.path.as_deref(), Some("saltation_loglaw_hex_t1.mcap"));
    // Everything else is the base's, key for key.
    let mut same = child.clone();
    same.name = base.name.clone();
    same.description = base.description.clone();
    same.fluid.friction_velocity = base.fluid.friction_velocity;
    same.output.path = base.output.path.clone();
    assert_eq!(format!("{same:?}"), format!("{base:?}"));
}

#[test]
fn a_missing_base_is_refused_naming_extends() {
    let err = Case::from_toml_str("extends = \"no_such_case.toml\"\nname = \"x\"\n", "cases/x.toml").unwrap_err();
    let text = err.to_string();
    assert!(text.contains("`extends`") && text.contains("no_such_case.toml"), "{text}");
}
