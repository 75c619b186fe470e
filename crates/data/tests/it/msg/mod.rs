//! The message layer: schemas read from the definitions logs carry, ROS 1 and CDR round trips of
//! the standard and a vendor message, hand-computed byte layouts, hostile bytes and schemas, and
//! field paths checked against schemas.

pub mod defs;
mod fuzz;
mod hostile;
mod layout;
mod paths;
mod roundtrip;
mod schema;

use mshgnn_data::msg::{ArrayLen, FieldType, Primitive, Schema, TimeKind, TypeId, Value};

/// A deterministic value of every field of `schema`'s top type, varied by `seed` (floats of
/// `float32` fields exact in `f32`, stamps normalised), for encode -> decode round trips.
pub fn sample(schema: &Schema, seed: u64) -> Value {
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    sample_struct(schema, schema.top_id(), &mut state)
}

fn next(state: &mut u64) -> u64 {
    // SplitMix64.
    *state = state.wrapping_add(0x9E3779B97F4A7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
    z ^ (z >> 31)
}

fn sample_struct(schema: &Schema, id: TypeId, state: &mut u64) -> Value {
    let fields = schema
        .ty(id)
        .fields
        .iter()
        .map(|f| {
            let v = match f.array {
                None => sample_elem(schema, f.ty, state),
                Some(ArrayLen::Fixed(n)) => {
                    Value::Array((0..n).map(|_| sample_elem(schema, f.ty, state)).collect())
                }
                Some(ArrayLen::Dynamic) => {
                    let n = (next(state) % 5) as usize;
                    Value::Array((0..n).map(|_| sample_elem(schema, f.ty, state)).collect())
                }
                Some(ArrayLen::Bounded(b)) => {
                    let n = (next(state) % (b as u64 + 1)) as usize;
                    Value::Array((0..n).map(|_| sample_elem(schema, f.ty, state)).collect())
                }
            };
            (f.name.clone(), v)
        })
        .collect();
    Value::Struct(fields)
}

fn sample_elem(schema: &Schema, ty: FieldType, state: &mut u64) -> Value {
    let r = next(state);
    match ty {
        FieldType::Nested(id) => sample_struct(schema, id, state),
        FieldType::Primitive(p) => match p {
            Primitive::Bool => Value::Bool(r & 1 == 1),
            Primitive::Int8 => Value::I64(i64::from(r as i8)),
            Primitive::UInt8 => Value::U64(u64::from(r as u8)),
            Primitive::Int16 => Value::I64(i64::from(r as i16)),
            Primitive::UInt16 => Value::U64(u64::from(r as u16)),
            Primitive::Int32 => Value::I64(i64::from(r as i32)),
            Primitive::UInt32 => Value::U64(u64::from(r as u32)),
            Primitive::Int64 => Value::I64(r as i64),
            Primitive::UInt64 => Value::U64(r),
            Primitive::Float32 => Value::F64(f64::from((r % 20001) as f32 / 64.0 - 150.0)),
            Primitive::Float64 => Value::F64((r % 2_000_001) as f64 * 1e-3 - 1000.0),
            Primitive::String | Primitive::WString => {
                let n = (r % 7) as usize;
                Value::String("legs_ü".chars().cycle().take(n).collect())
            }
            Primitive::Time(kind) => {
                let nsec = (r % 1_000_000_000) as u32;
                let sec = match kind {
                    TimeKind::Ros1Time => i64::from((r >> 32) as u32 >> 1),
                    _ => i64::from((r >> 32) as i32 >> 1),
                };
                Value::Time { sec, nsec }
            }
        },
    }
}
