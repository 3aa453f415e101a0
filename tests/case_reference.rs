//! The case-file reference (docs/guide/case-files.md) against the parser it documents: the
//! committed table is the one generated from the rows each room of `src/case/` holds, every key
//! the parser takes has a row and every row names a key it takes, and each default the table
//! gives as a value is the value the parser gives an absent key.

use saltus::case::keys::{self, Key};
use saltus::case::*;
use serde::de::{DeserializeOwned, Error as _, Visitor, value::Error};
use std::fmt::Debug;

/// A deserializer that only records the field names a struct asks for.
struct Capture<'a>(&'a mut Vec<&'static str>);

impl<'de> serde::Deserializer<'de> for Capture<'_> {
    type Error = Error;
    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Error> {
        Err(Error::custom("not a struct"))
    }
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, Error> {
        self.0.extend(fields);
        Err(Error::custom("fields captured"))
    }
    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf option
        unit unit_struct newtype_struct seq tuple tuple_struct map enum identifier ignored_any
    }
}

fn fields_of<T: DeserializeOwned>() -> Vec<&'static str> {
    let mut fields = Vec::new();
    let _ = T::deserialize(Capture(&mut fields));
    assert!(!fields.is_empty(), "{} is not a struct", std::any::type_name::<T>());
    fields
}

/// `Debug` of table `path` parsed alone from `body`.
fn parse<T: DeserializeOwned + Debug>(body: &str) -> Result<String, String> {
    toml::from_str::<T>(body).map(|v| format!("{v:?}")).map_err(|e| e.to_string())
}

/// Each table of the case file: its path, the fields its type takes, the least body it parses
/// from, and how to parse it.
type Table = (&'static str, Vec<&'static str>, &'static str, fn(&str) -> Result<String, String>);

fn tables() -> Vec<Table> {
    vec![
        ("", fields_of::<Case>(), "[time]\nstep = 1e-3\nend = 1.0\noutput_interval = 1e-2\n", parse::<Case>),
        ("fluid", fields_of::<FluidSpec>(), "kind = \"log_law\"\n", parse::<FluidSpec>),
        ("fluid.les", fields_of::<LesSpec>(), "cells = [4, 4, 4]\nsize = [1.0, 1.0, 1.0]\n", parse::<LesSpec>),
        ("particles", fields_of::<ParticlesSpec>(), "", parse::<ParticlesSpec>),
        (
            "particles.grains",
            fields_of::<GrainSpec>(),
            "diameter = 1e-3\ndensity = 2650.0\nposition = [0.0, 0.0, 0.0]\n",
            parse::<GrainSpec>,
        ),
        (
            "particles.generator",
            fields_of::<GeneratorSpec>(),
            "count = 1\ndiameter = 1e-3\ndensity = 2650.0\nregion_min = [0.0, 0.0, 0.0]\nregion_max = [1.0, 1.0, 1.0]\n",
            parse::<GeneratorSpec>,
        ),
        (
            "particles.lattice",
            fields_of::<LatticeSpec>(),
            "counts = [1, 1, 1]\nspacing = 2e-3\norigin = [0.0, 0.0, 0.0]\ndiameter = 1e-3\ndensity = 2650.0\n",
            parse::<LatticeSpec>,
        ),
        (
            "particles.hex_bed",
            fields_of::<HexBedSpec>(),
            "layers = 1\nextent = [1e-2, 1e-2]\nbase = 0.0\ndiameter = 1e-3\ndensity = 2650.0\n",
            parse::<HexBedSpec>,
        ),
        ("particles.bed_file", fields_of::<BedFileSpec>(), "path = \"bed.csv\"\n", parse::<BedFileSpec>),
        ("forces", fields_of::<ForcesSpec>(), "", parse::<ForcesSpec>),
        ("forces.drag", fields_of::<DragSpec>(), "", parse::<DragSpec>),
        ("forces.lift", fields_of::<LiftSpec>(), "", parse::<LiftSpec>),
        ("forces.added_mass", fields_of::<AddedMassSpec>(), "", parse::<AddedMassSpec>),
        ("forces.basset", fields_of::<BassetSpec>(), "method = \"window_tail\"\n", parse::<BassetSpec>),
        ("contacts", fields_of::<ContactsSpec>(), "", parse::<ContactsSpec>),
        ("walls", fields_of::<WallSpec>(), "point = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n", parse::<WallSpec>),
        ("surfaces", fields_of::<SurfaceSpec>(), "shape = \"ball\"\n", parse::<SurfaceSpec>),
        ("domain", fields_of::<DomainSpec>(), "", parse::<DomainSpec>),
        ("time", fields_of::<TimeSpec>(), "step = 1e-3\nend = 1.0\noutput_interval = 1e-2\n", parse::<TimeSpec>),
        ("integrator", fields_of::<IntegratorSpec>(), "", parse::<IntegratorSpec>),
        ("output", fields_of::<OutputSpec>(), "", parse::<OutputSpec>),
        ("statistics", fields_of::<StatisticsSpec>(), "rest_level = 0.0\nbed_top = 0.0\n", parse::<StatisticsSpec>),
    ]
}

/// The table a dotted key sits in, and its name there.
fn split(key: &str) -> (&str, &str) {
    key.rsplit_once('.').unwrap_or(("", key))
}

#[test]
fn the_committed_case_file_reference_is_the_generated_one() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/guide/case-files.md")).unwrap();
    let start = doc.find(keys::TABLE_HEADER).expect("the reference table's header in docs/guide/case-files.md");
    let committed: String = doc[start..].lines().take_while(|l| l.starts_with('|')).flat_map(|l| [l, "\n"]).collect();
    let generated = keys::reference_markdown();
    for (k, (c, g)) in committed.lines().zip(generated.lines()).enumerate() {
        assert_eq!(c, g, "row {k} of the reference differs: regenerate it with `saltus schema --markdown`");
    }
    assert_eq!(committed.lines().count(), generated.lines().count(), "regenerate with `saltus schema --markdown`");
}

#[test]
fn every_key_the_parser_takes_has_a_row_and_every_row_names_one() {
    let tables = tables();
    let named: Vec<String> = keys::rows().flat_map(Key::keys).collect();
    for (path, fields, _, _) in &tables {
        for f in fields {
            let key = if path.is_empty() { f.to_string() } else { format!("{path}.{f}") };
            assert!(
                named.iter().any(|n| *n == key || n.starts_with(&format!("{key}."))),
                "`{key}` is taken by the parser but has no row in the reference"
            );
        }
    }
    for key in &named {
        // `extends` is read (and removed) before the case is parsed (src/case/extends.rs).
        if key == "extends" {
            continue;
        }
        let (table, name) = split(key);
        let t = tables.iter().find(|t| t.0 == table);
        assert!(
            t.is_some_and(|t| t.1.contains(&name)),
            "the reference names `{key}`, which the parser does not take (table `{table}`)"
        );
    }
}

#[test]
fn each_default_the_reference_gives_is_the_value_of_an_absent_key() {
    let tables = tables();
    let mut checked = 0;
    for row in keys::rows() {
        for (key, value) in row.keys().into_iter().zip(row.defaults()) {
            let Some(value) = value else { continue };
            let (table, name) = split(&key);
            let Some((_, _, body, parse)) = tables.iter().find(|t| t.0 == table) else { continue };
            // A key that is itself a table is not a value.
            if tables.iter().any(|t| t.0 == key) {
                continue;
            }
            // A key the least body must give has no default there.
            if body.lines().any(|l| l.starts_with(&format!("{name} ="))) {
                panic!("`{key}` has the default {value}, yet table `{table}` does not parse without it");
            }
            let absent = parse(body).unwrap_or_else(|e| panic!("table `{table}` from its least body: {e}"));
            // An optional key is None when absent; its default column says what that means.
            if absent.contains(&format!(" {name}: None")) {
                continue;
            }
            let given = parse(&format!("{name} = {value}\n{body}"))
                .unwrap_or_else(|e| panic!("`{key} = {value}` (the reference's default) does not parse: {e}"));
            assert_eq!(given, absent, "`{key}`: the reference's default {value} is not what an absent key gives");
            checked += 1;
        }
    }
    assert!(checked >= 30, "only {checked} defaults checked");
}
