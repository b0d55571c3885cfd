//! Sweeps: one case whose parameters take each of a list of values, expanded into
//! ordinary cases when the suite is read, so that the engine, shards and merges see
//! nothing new. A stress study is a suite of sweeps; the report reads each sweep's cases
//! back in order ([`Suite::sweep_points`]) to plot them against the swept value and find
//! where the verdict stops being a pass.

use super::error::FieldError;
use super::locate::JsonPath;
use super::spec::Case;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// The most cases one sweep may expand into.
pub const MAX_SWEEP_VALUES: usize = 256;

/// One case run at each of a list of values of its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// What the swept value means, for the report's axis (e.g. `"scale"`, `"albedo"`).
    pub parameter: String,
    /// JSON pointers (RFC 6901) into `case`, e.g. `"/scene/furnace_sphere/radius"`: each
    /// is set to the value, or, with `"how": "multiply"`, each number at it (a number or
    /// an array of numbers) is multiplied by it (or by a power of it: a point light's
    /// intensity scales with the square of lengths). At least one.
    pub vary: Vec<Vary>,
    #[serde(default)]
    pub how: SweepHow,
    pub values: SweepValues,
    /// The case at the sweep's base; each value's case is named
    /// `"<name> · <parameter> = <value>"`.
    pub case: Case,
}

/// A field a sweep varies: a JSON pointer, or a pointer with the power of the value its
/// numbers are multiplied by (`"how": "multiply"` only).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged, deny_unknown_fields)]
pub enum Vary {
    Pointer(String),
    Power { pointer: String, power: i32 },
}

impl Vary {
    fn pointer(&self) -> &str {
        match self {
            Vary::Pointer(p) | Vary::Power { pointer: p, .. } => p,
        }
    }
    fn power(&self) -> i32 {
        match self {
            Vary::Pointer(_) => 1,
            Vary::Power { power, .. } => *power,
        }
    }
}

/// What a sweep does with the fields it varies.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SweepHow {
    /// Replace the field by the value.
    #[default]
    Set,
    /// Multiply every number in the field by the value (a scale: geometry and distances
    /// together).
    Multiply,
}

/// The values of a sweep, in the order the report reads them (a breaking point is the
/// first value, in this order, whose verdict is not a pass).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SweepValues {
    /// These values, each finite.
    List(Vec<f64>),
    /// `steps` values from `from` to `to` (both included, of one sign, non-zero), evenly
    /// spaced in logarithm: `from · (to/from)^(i/(steps − 1))`, rounded to 12 digits so
    /// that decades come out as powers of ten.
    LogRange { from: f64, to: f64, steps: u32 },
}

impl SweepValues {
    /// The values, in order.
    pub fn values(&self) -> Vec<f64> {
        match self {
            SweepValues::List(v) => v.clone(),
            SweepValues::LogRange { from, to, steps } => {
                let n = *steps as usize;
                if n == 1 {
                    return vec![*from];
                }
                let (a, b) = (from.abs().ln(), to.abs().ln());
                (0..n)
                    .map(|i| {
                        let v = from.signum() * (a + (b - a) * i as f64 / (n - 1) as f64).exp();
                        format!("{v:.11e}").parse().unwrap_or(v)
                    })
                    .collect()
            }
        }
    }

    /// Whether the report plots these values on a logarithmic axis.
    pub fn logarithmic(&self) -> bool {
        match self {
            SweepValues::LogRange { .. } => true,
            SweepValues::List(v) => {
                let positive = v.iter().all(|&x| x > 0.0);
                let (lo, hi) = v
                    .iter()
                    .fold((f64::INFINITY, 0.0_f64), |(l, h), &x| (l.min(x), h.max(x)));
                positive && hi / lo >= 100.0
            }
        }
    }

    fn check(&self, at: &JsonPath) -> Result<(), FieldError> {
        match self {
            SweepValues::List(v) => {
                if v.is_empty() {
                    return Err(FieldError::new(at.key("list"), "the list has no values"));
                }
                if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                    return Err(FieldError::new(
                        at.key("list").index(i),
                        format!("{} is not finite", v[i]),
                    ));
                }
                if v.len() > MAX_SWEEP_VALUES {
                    return Err(FieldError::new(
                        at.key("list"),
                        format!(
                            "{} values are over the limit of {MAX_SWEEP_VALUES}",
                            v.len()
                        ),
                    ));
                }
            }
            SweepValues::LogRange { from, to, steps } => {
                let at = at.key("log_range");
                for (field, v) in [("from", from), ("to", to)] {
                    if !v.is_finite() || *v == 0.0 {
                        return Err(FieldError::new(
                            at.key(field),
                            format!("{v} is outside the finite non-zero numbers"),
                        ));
                    }
                }
                if from.signum() != to.signum() {
                    return Err(FieldError::new(
                        at.key("to"),
                        format!("{to} and `from` {from} differ in sign: a logarithmic range needs one sign"),
                    ));
                }
                if !(1..=MAX_SWEEP_VALUES as u32).contains(steps) {
                    return Err(FieldError::new(
                        at.key("steps"),
                        format!("{steps} is outside [1, {MAX_SWEEP_VALUES}]"),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// One case of a sweep: which sweep, at which value.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint {
    pub sweep: usize,
    pub value: f64,
    pub case: Case,
}

impl Sweep {
    /// The name of the case at `value`.
    pub fn case_name(&self, value: f64) -> String {
        format!("{} · {} = {value:e}", self.case.name, self.parameter)
    }

    /// The sweep's cases, one per value, in order; `at` is the sweep's path (errors name
    /// the pointer or the value that cannot be applied).
    pub fn expand(&self, index: usize, at: &JsonPath) -> Result<Vec<SweepPoint>, FieldError> {
        if self.parameter.trim().is_empty() {
            return Err(FieldError::new(
                at.key("parameter"),
                "name the swept parameter (it labels the report's axis)",
            ));
        }
        if self.vary.is_empty() {
            return Err(FieldError::new(
                at.key("vary"),
                "give at least one JSON pointer into the case",
            ));
        }
        self.values.check(&at.key("values"))?;
        let base = serde_json::to_value(&self.case)
            .map_err(|e| FieldError::new(at.key("case"), e.to_string()))?;
        let mut out = Vec::new();
        for value in self.values.values() {
            let mut v = base.clone();
            for (j, vary) in self.vary.iter().enumerate() {
                let pointer = vary.pointer();
                let fail = |m: String| FieldError::new(at.key("vary").index(j), m);
                let field = v.pointer_mut(pointer).ok_or_else(|| {
                    fail(format!(
                        "{pointer:?} names no field of the case (a JSON pointer such as \"/scene/furnace_sphere/radius\"; a field left at its default must be written in the case to be swept)"
                    ))
                })?;
                match (self.how, vary.power()) {
                    (SweepHow::Set, 1) => *field = Value::from(value),
                    (SweepHow::Set, _) => {
                        return Err(fail(
                            "a power applies to a multiplied field: set `\"how\": \"multiply\"`"
                                .into(),
                        ))
                    }
                    (SweepHow::Multiply, power) => multiply(field, value.powi(power))
                        .map_err(|m| fail(format!("{pointer:?}: {m}")))?,
                }
            }
            let name = self.case_name(value);
            v["name"] = Value::from(name.clone());
            let case: Case = serde_json::from_value(v).map_err(|e| {
                FieldError::new(
                    at.key("case"),
                    format!(
                        "at {} = {value:e} the case is not valid: {e}",
                        self.parameter
                    ),
                )
            })?;
            out.push(SweepPoint {
                sweep: index,
                value,
                case,
            });
        }
        Ok(out)
    }
}

/// Multiplies every number in `field` (a number or an array of numbers) by `by`.
fn multiply(field: &mut Value, by: f64) -> Result<(), String> {
    match field {
        Value::Number(n) => {
            let x = n.as_f64().ok_or("not a number")? * by;
            *field = Value::from(x);
            Ok(())
        }
        Value::Array(items) => items.iter_mut().try_for_each(|x| multiply(x, by)),
        _ => Err("a multiplied field must hold a number or an array of numbers".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ranges_land_on_decades() {
        let v = SweepValues::LogRange {
            from: 1e-6,
            to: 1e6,
            steps: 13,
        }
        .values();
        assert_eq!(v.len(), 13);
        for (i, x) in v.iter().enumerate() {
            assert_eq!(*x, 10f64.powi(i as i32 - 6), "{v:?}");
        }
        let down = SweepValues::LogRange {
            from: 1e-2,
            to: 1e-6,
            steps: 3,
        }
        .values();
        assert_eq!(down, [1e-2, 1e-4, 1e-6]);
    }

    #[test]
    fn multiply_scales_numbers_and_arrays_and_refuses_the_rest() {
        let mut v = serde_json::json!({"a": 2.0, "b": [1.0, [2.0, 3.0]], "c": "x"});
        multiply(&mut v["a"], 10.0).unwrap();
        multiply(&mut v["b"], 10.0).unwrap();
        assert_eq!(v["a"], 20.0);
        assert_eq!(v["b"], serde_json::json!([10.0, [20.0, 30.0]]));
        assert!(multiply(&mut v["c"], 10.0).is_err());
    }
}
