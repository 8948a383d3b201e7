//! A seeded, structure-aware mutator over TOML scenarios: parse to a `toml::Table`,
//! apply a few mutations (extreme numbers, deleted or duplicated keys, swapped types,
//! grown arrays, huge strings), serialise; now and then a byte-level mutation of the text.

use toml::{Table, Value};

/// SplitMix64: small, seedable, good enough to drive a mutator.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed ^ 0x9e37_79b9_7f4a_7c15)
    }
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
    pub fn chance(&mut self, percent: u64) -> bool {
        self.next() % 100 < percent
    }
    fn f64_in(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Paths to every value in the tree (keys and array indices).
#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

fn collect(v: &Value, path: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    out.push(path.clone());
    match v {
        Value::Table(t) => {
            for (k, x) in t {
                path.push(Step::Key(k.clone()));
                collect(x, path, out);
                path.pop();
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                path.push(Step::Index(i));
                collect(x, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn get_mut<'a>(v: &'a mut Value, path: &[Step]) -> Option<&'a mut Value> {
    let mut cur = v;
    for s in path {
        cur = match (s, cur) {
            (Step::Key(k), Value::Table(t)) => t.get_mut(k)?,
            (Step::Index(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(cur)
}

/// An extreme or odd replacement for a number.
fn extreme(rng: &mut Rng, old: Option<f64>) -> Value {
    let x = old.unwrap_or(1.0);
    match rng.below(22) {
        0 => Value::Float(0.0),
        1 => Value::Float(-0.0),
        2 => Value::Float(5e-324),
        3 => Value::Float(1e-310),
        4 => Value::Float(1e308),
        5 => Value::Float(-1e308),
        6 => Value::Float(f64::MAX),
        7 => Value::Float(f64::NAN),
        8 => Value::Float(f64::INFINITY),
        9 => Value::Float(f64::NEG_INFINITY),
        10 => Value::Integer(i64::MAX),
        11 => Value::Integer(i64::MIN),
        12 => Value::Integer(-1),
        13 => Value::Integer(0),
        14 => Value::Integer(1 << rng.below(63)),
        15 => Value::Float(x * 10f64.powi(rng.below(600) as i32 - 300)),
        16 => Value::Float(-x),
        17 => Value::Float(x * (1.0 + 1e-15)),
        18 => Value::String(["nan", "inf", "-inf", "1e999", "0x10", ""][rng.below(6)].into()),
        19 => Value::Float(rng.f64_in(-1e3, 1e3)),
        20 => Value::Integer(rng.below(1 << 20) as i64),
        _ => Value::Float(x.ceil() + 0.5),
    }
}

/// A value of another type.
fn other_type(rng: &mut Rng, old: &Value) -> Value {
    match rng.below(6) {
        0 => Value::String("x".repeat(1 + rng.below(64))),
        1 => Value::Boolean(rng.chance(50)),
        2 => Value::Array(vec![old.clone(); rng.below(4)]),
        3 => Value::Table(Table::new()),
        4 => Value::Integer(rng.below(10) as i64),
        _ => Value::Float(0.5),
    }
}

fn mutate_once(rng: &mut Rng, root: &mut Value) {
    let mut paths = Vec::new();
    collect(root, &mut Vec::new(), &mut paths);
    let path = paths[rng.below(paths.len())].clone();
    let Some(v) = get_mut(root, &path) else {
        return;
    };
    match rng.below(10) {
        // Numbers: extremes (most of the weight).
        0..=4 => {
            let old = match v {
                Value::Float(x) => Some(*x),
                Value::Integer(i) => Some(*i as f64),
                _ => None,
            };
            if old.is_some() || rng.chance(20) {
                *v = extreme(rng, old);
            }
        }
        // Delete a key of this table (or of the parent).
        5 => match v {
            Value::Table(t) if !t.is_empty() => {
                let k = t.keys().nth(rng.below(t.len())).cloned().unwrap();
                t.remove(&k);
            }
            Value::Array(a) if !a.is_empty() => {
                a.remove(rng.below(a.len()));
            }
            _ => {}
        },
        // Duplicate a key under a new (or a long) name.
        6 => {
            if let Value::Table(t) = v
                && let Some((k, x)) = t.iter().nth(rng.below(t.len().max(1)))
            {
                let name = if rng.chance(10) {
                    "k".repeat(1 << rng.below(20))
                } else {
                    format!("{k}_{}", rng.below(10))
                };
                let x = x.clone();
                t.insert(name, x);
            }
        }
        // Swap the type.
        7 => *v = other_type(rng, v),
        // Grow an array (repeat its elements), or make a huge string.
        8 => match v {
            Value::Array(a) if !a.is_empty() && a.len() < 100_000 => {
                let n = [2, 10, 100, 1000, 10_000][rng.below(5)];
                let items = a.clone();
                for i in 0..n {
                    a.push(items[i % items.len()].clone());
                }
            }
            // Up to ~1 MB (repeated growth of one string must not reach gigabytes).
            Value::String(s) if !s.is_empty() => {
                let n = 1 + rng.below((1 << 20) / s.len().max(1)).min(1 << 16);
                *s = s.repeat(n);
            }
            _ => {}
        },
        // Copy another value here (structure from elsewhere in the file).
        _ => {
            let from = paths[rng.below(paths.len())].clone();
            let src = get_mut(root, &from).map(|x| x.clone());
            if let (Some(src), Some(v)) = (src, get_mut(root, &path)) {
                *v = src;
            }
        }
    }
}

/// One mutated input from `seed_text` (a shipped scenario).
pub fn mutate(rng: &mut Rng, seed_text: &str) -> String {
    let Ok(table) = seed_text.parse::<Table>() else {
        return seed_text.to_string();
    };
    let mut root = Value::Table(table);
    for _ in 0..1 + rng.below(4) {
        mutate_once(rng, &mut root);
    }
    let mut text = match &root {
        Value::Table(t) => toml::to_string(t).unwrap_or_default(),
        _ => String::new(),
    };
    // Grown arrays copied into each other can reach gigabytes: cut the text just past the
    // parser's size bound (vtol-sim refuses it before parsing, which is what is tested).
    let cap = vtol_sim::scenario::check::MAX_SCENARIO_BYTES as usize + 1;
    if text.len() > cap {
        let mut end = cap;
        while !text.is_char_boundary(end) {
            end += 1;
        }
        text.truncate(end);
    }
    // Now and then a byte-level mutation (parser robustness).
    if rng.chance(5) && !text.is_empty() {
        let mut bytes = text.into_bytes();
        for _ in 0..1 + rng.below(4) {
            let i = rng.below(bytes.len());
            let alphabet = b"=[]{}\"'.,#\n0-9e+";
            bytes[i] = alphabet[rng.below(alphabet.len())];
        }
        text = String::from_utf8_lossy(&bytes).into_owned();
    }
    text
}
