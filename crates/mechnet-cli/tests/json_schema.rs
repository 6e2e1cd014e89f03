//! Every bundled example's `--json` output against the schema documented for it in
//! docs/schema/: the right types, every required field, and no field the schema does not
//! describe.

mod common;

use common::{mechnet, root};
use serde_json::Value;

/// `value` against `schema` (a subset of JSON Schema 2020-12: `$ref` into `$defs`, `allOf`,
/// `anyOf`, `oneOf`, `type`, `enum`, `const`, `properties`, `required`, `items`), objects
/// closed: a key no (sub)schema names is an error.
fn validate(value: &Value, schema: &Value, root: &Value, at: &str) -> Result<(), String> {
    let schema = resolve(schema, root);
    // `{}` (or `true`) admits anything.
    if schema.as_object().is_some_and(|o| o.is_empty()) || schema == &Value::Bool(true) {
        return Ok(());
    }
    if let Some(all) = schema["allOf"].as_array() {
        for s in all {
            validate_open(value, s, root, at)?;
        }
    }
    for key in ["anyOf", "oneOf"] {
        if let Some(alternatives) = schema[key].as_array() {
            let errors: Vec<String> = alternatives.iter().filter_map(|s| validate(value, s, root, at).err()).collect();
            if errors.len() == alternatives.len() {
                return Err(format!("{at}: matches none of {key}: {}", errors.join(" | ")));
            }
        }
    }
    validate_open(value, schema, root, at)?;
    if let Value::Object(map) = value
        && (schema.get("properties").is_some() || schema.get("allOf").is_some())
    {
        let known = properties(schema, root);
        for key in map.keys() {
            if !known.contains(key) {
                return Err(format!("{at}: `{key}` is not in the schema"));
            }
        }
    }
    Ok(())
}

/// The schema's own checks, without closing the object.
fn validate_open(value: &Value, schema: &Value, root: &Value, at: &str) -> Result<(), String> {
    let schema = resolve(schema, root);
    if let Some(t) = schema.get("type") {
        let types: Vec<&str> = match t {
            Value::String(s) => vec![s.as_str()],
            Value::Array(a) => a.iter().filter_map(Value::as_str).collect(),
            _ => vec![],
        };
        let ok = types.iter().any(|t| match *t {
            "null" => value.is_null(),
            "boolean" => value.is_boolean(),
            "integer" => value.is_i64() || value.is_u64(),
            "number" => value.is_number(),
            "string" => value.is_string(),
            "array" => value.is_array(),
            "object" => value.is_object(),
            _ => false,
        });
        if !ok {
            return Err(format!("{at}: {value} is not of type {types:?}"));
        }
    }
    if let Some(options) = schema["enum"].as_array()
        && !options.contains(value)
    {
        return Err(format!("{at}: {value} is not one of {options:?}"));
    }
    if let Some(c) = schema.get("const")
        && c != value
    {
        return Err(format!("{at}: {value} is not {c}"));
    }
    if let (Value::Object(map), Some(props)) = (value, schema["properties"].as_object()) {
        for (key, sub) in props {
            if let Some(v) = map.get(key) {
                validate(v, sub, root, &format!("{at}.{key}"))?;
            }
        }
        for key in schema["required"].as_array().into_iter().flatten().filter_map(Value::as_str) {
            if !map.contains_key(key) {
                return Err(format!("{at}: the required `{key}` is missing"));
            }
        }
    }
    if let (Value::Array(items), Some(sub)) = (value, schema.get("items")) {
        for (i, v) in items.iter().enumerate() {
            validate(v, sub, root, &format!("{at}[{i}]"))?;
        }
    }
    Ok(())
}

fn resolve<'a>(schema: &'a Value, root: &'a Value) -> &'a Value {
    match schema["$ref"].as_str().and_then(|r| r.strip_prefix("#/$defs/")) {
        Some(name) => resolve(&root["$defs"][name], root),
        None => schema,
    }
}

/// Every property a schema names, through `$ref` and `allOf`.
fn properties(schema: &Value, root: &Value) -> Vec<String> {
    let schema = resolve(schema, root);
    let mut out: Vec<String> =
        schema["properties"].as_object().map(|p| p.keys().cloned().collect()).unwrap_or_default();
    for s in schema["allOf"].as_array().into_iter().flatten() {
        out.extend(properties(s, root));
    }
    out
}

fn output(args: &[&str], stdin: Option<&str>) -> Value {
    let mut cmd = mechnet();
    cmd.current_dir(root()).args(args);
    if let Some(text) = stdin {
        cmd.write_stdin(text);
    }
    let out = cmd.output().unwrap();
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{args:?}: {e}: {}", String::from_utf8_lossy(&out.stderr)))
}

#[test]
fn every_bundled_output_matches_its_documented_schema() {
    let runs: Vec<(&str, Value)> = vec![
        ("compile", output(&["compile", "networks/fsae.mnet", "--json"], None)),
        ("compile", output(&["compile", "networks/bridges.mnet", "--json"], None)),
        (
            "analyze",
            output(
                &[
                    "analyze",
                    "networks/fsae.mnet",
                    "--vehicle",
                    "series_quarter",
                    "--vehicle",
                    "base_roll",
                    "--vehicle",
                    "base_pitch",
                    "--state-space",
                    "--roughness",
                    "5e-7",
                    "--speed",
                    "25",
                    "--json",
                ],
                None,
            ),
        ),
        ("analyze", output(&["analyze", "networks/fsae_full.mnet", "--vehicle", "fsae", "--json"], None)),
        (
            "simulate",
            output(&["simulate", "networks/fsae.mnet", "--vehicle", "base_quarter", "--road", "hump", "--json"], None),
        ),
        (
            "simulate",
            output(
                &[
                    "simulate",
                    "networks/fsae_full.mnet",
                    "--vehicle",
                    "fsae",
                    "--road",
                    "kerb_left",
                    "--until",
                    "1s",
                    "--json",
                    "--histories",
                ],
                None,
            ),
        ),
        ("optimize", output(&["optimize", "networks/paper/quarter.mnet", "--json"], None)),
        // A study that cannot run (J1 of a car without damping): its error, located.
        (
            "optimize",
            output(
                &["optimize", "-", "--json"],
                Some(
                    "param kl = 24 kN/m in 20 kN/m .. 28 kN/m\nnetwork bare = spring(kl)\n\
                     vehicle undamped = quarter_car {\n  sprung_mass = 250 kg\n  unsprung_mass = 35 kg\n  \
                     tyre_stiffness = 150 kN/m\n  strut = bare\n}\n\
                     optimize bad {\n  vehicle = undamped\n  vary = kl\n  minimize = J1\n}\n",
                ),
            ),
        ),
        ("list", output(&["list", "networks/fsae.mnet", "--json"], None)),
        ("export", output(&["export", "networks/fsae.mnet", "--vehicle", "series_quarter", "--to", "json"], None)),
        (
            "check",
            output(
                &["check", "networks/candidates", "tests/check/failing.mnet", "tests/check/bad.mnet", "--json"],
                None,
            ),
        ),
        ("diagnostics", output(&["compile", "-", "--json"], Some("network a = spring(q) | damper(3 kg)\n"))),
        ("search", output(&["search", "networks/search.mnet", "--json"], None)),
        ("search", output(&["search", "networks/search.mnet", "--json", "--shard", "2/3"], None)),
        ("search", output(&["search", "networks/passive.mnet", "--json"], None)),
        ("sweep", output(&["sweep", "networks/sweep.mnet", "--json"], None)),
    ];
    for (command, value) in runs {
        let path = root().join(format!("docs/schema/{command}.json"));
        let schema: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        if let Err(e) = validate(&value, &schema, &schema, command) {
            panic!("{command}: {e}");
        }
    }
}

#[test]
fn the_validator_rejects_an_undocumented_field_and_a_wrong_type() {
    let schema: Value =
        serde_json::from_str(&std::fs::read_to_string(root().join("docs/schema/list.json")).unwrap()).unwrap();
    let mut good = output(&["list", "networks/fsae.mnet", "--json"], None);
    assert!(validate(&good, &schema, &schema, "list").is_ok());
    good["networks"][0]["colour"] = Value::from("blue");
    assert!(validate(&good, &schema, &schema, "list").unwrap_err().contains("`colour` is not in the schema"));
    let mut wrong = output(&["list", "networks/fsae.mnet", "--json"], None);
    wrong["parameters"][0]["value"] = Value::from("24 kN/m");
    assert!(validate(&wrong, &schema, &schema, "list").is_err());
}
