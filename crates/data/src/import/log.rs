//! Signals read from a ROS 1 bag or an MCAP file: each mapped topic and field path bound to the
//! channel's schema (checked before any message is read), then the messages streamed, keeping
//! only the mapped numbers (one `f64` per value) and their times.

use super::error::ImportError;
use super::mapping::{QuatOrder, Stamp};
use super::plan::{Elem, Plan, PlannedSignal};
use super::read::{Origin, Read};
use super::resample::Series;
use crate::logs::LogReader;
use crate::msg::{self, FieldKind, FieldPath, MessageEncoding, Schema, Value};
use crate::solo::Progress;
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// How a source's values sit in each message.
#[derive(Debug, Clone)]
enum Layout {
    /// One element per message, its components at these paths.
    Single(Vec<FieldPath>),
    /// An array of elements per message; in each element the components at these (relative)
    /// paths; which element is which by a names field or a fixed list.
    Array {
        array: FieldPath,
        comps: Vec<FieldPath>,
        order: Order,
    },
}

#[derive(Debug, Clone)]
enum Order {
    /// Names read from this field of every message.
    Names(FieldPath),
    /// Robot element -> array position, from the mapping's `elements`.
    Listed(Vec<usize>),
}

/// One topic read for one signal (or one element of it, for a `{joint}`/`{foot}` topic).
struct Source {
    signal: usize,
    topic: String,
    field: String,
    layout: Layout,
    /// Signal columns the values fill.
    dest: Vec<usize>,
    /// The last sample's time.
    last: Option<i64>,
    /// For [`Order::Names`]: the last names seen and robot element -> array position.
    names_seen: Vec<String>,
    positions: Vec<usize>,
}

/// A log with its sources bound, ready to stream.
pub struct BoundLog {
    reader: LogReader,
    sources: Vec<Source>,
    /// Per channel id: schema, encoding, whether `header.stamp` is used, and its sources.
    channels: HashMap<u32, (Schema, MessageEncoding, Option<FieldPath>, Vec<usize>)>,
    topics: Vec<String>,
}

impl BoundLog {
    /// What each source reads, in the order [`stream`] numbers them, with empty series.
    pub fn templates(&self) -> Vec<Read> {
        self.sources
            .iter()
            .map(|s| Read {
                signal: s.signal,
                series: Series::new(s.dest.len()),
                dest: s.dest.clone(),
                topic: s.topic.clone(),
                field: s.field.clone(),
                origin: Origin::Log,
            })
            .collect()
    }

    /// The messages the index counts on the mapped topics.
    pub fn message_count(&self) -> u64 {
        let topics: Vec<&str> = self.topics.iter().map(String::as_str).collect();
        self.reader.message_count_of(Some(&topics)).unwrap_or(0)
    }
}

fn field_err(file: &Path, topic: &str, field: &str, problem: impl Into<String>) -> ImportError {
    ImportError::Field {
        file: file.to_path_buf(),
        topic: topic.to_string(),
        field: field.to_string(),
        problem: problem.into(),
    }
}

fn parse_path(file: &Path, topic: &str, text: &str) -> Result<FieldPath, ImportError> {
    FieldPath::parse(text).map_err(|e| field_err(file, topic, text, e.to_string()))
}

/// Joins path texts with a dot where both are non-empty.
fn join(a: &str, b: &str) -> String {
    match (a.is_empty(), b.is_empty()) {
        (true, _) => b.to_string(),
        (_, true) => a.to_string(),
        _ => format!("{a}.{b}"),
    }
}

/// The component paths (relative to `at`, checked in `schema` as `prefix + at + comp`) of an
/// element with `comps` components.
fn components(
    schema: &Schema,
    file: &Path,
    topic: &str,
    prefix: &str,
    at: &str,
    comps: usize,
    order: QuatOrder,
) -> Result<Vec<String>, ImportError> {
    let full = join(prefix, at);
    let resolve = |text: &str| -> Result<FieldKind, ImportError> {
        let p = parse_path(file, topic, text)?;
        schema
            .resolve(&p)
            .map_err(|e| field_err(file, topic, text, e.to_string()))
    };
    let kind = resolve(&full)?;
    let shown = if full.is_empty() {
        "(the message)"
    } else {
        &full
    };
    if comps == 1 {
        if kind.is_number() {
            return Ok(vec![at.to_string()]);
        }
        return Err(field_err(
            file,
            topic,
            shown,
            format!("is {kind:?}, and the signal needs one number per element"),
        ));
    }
    let axes = ["x", "y", "z", "w"];
    let logged: Vec<usize> = match (comps, order) {
        (4, QuatOrder::Wxyz) => vec![1, 2, 3, 0], // store component c is logged at position
        _ => (0..comps).collect(),
    };
    match kind {
        FieldKind::Struct { .. } => axes[..comps]
            .iter()
            .map(|a| {
                let rel = join(at, a);
                let k = resolve(&join(prefix, &rel))?;
                if !k.is_number() {
                    return Err(field_err(file, topic, &join(prefix, &rel), "is not a number"));
                }
                Ok(rel)
            })
            .collect(),
        FieldKind::Array { .. } => logged
            .iter()
            .map(|&i| {
                let rel = format!("{at}[{i}]");
                let k = resolve(&join(prefix, &rel))?;
                if !k.is_number() {
                    return Err(field_err(file, topic, &join(prefix, &rel), "is not a number"));
                }
                Ok(rel)
            })
            .collect(),
        other => Err(field_err(
            file,
            topic,
            shown,
            format!(
                "is {other:?}; the signal needs {comps} numbers (a struct with fields {}, or an array)",
                axes[..comps].join(", ")
            ),
        )),
    }
}

/// Binds every mapped signal that has a topic to `reader`'s channels and schemas.
///
/// # Errors
/// [`ImportError::MissingTopic`], or [`ImportError::Field`] naming the topic and the field
/// path that the schema lacks or that has the wrong kind.
pub fn bind(
    reader: LogReader,
    plan: &Plan,
    stamp: Stamp,
    signals: &[PlannedSignal],
) -> Result<BoundLog, ImportError> {
    let file = reader.path().to_path_buf();
    let mut sources = Vec::new();
    let mut schemas: HashMap<u32, (Schema, MessageEncoding, Option<FieldPath>, Vec<usize>)> =
        HashMap::new();
    let mut topics: Vec<String> = Vec::new();
    for (si, sig) in signals.iter().enumerate() {
        let spec = &sig.spec;
        let Some(topic_pattern) = &spec.topic else {
            return Err(ImportError::Mapping {
                path: file.clone(),
                problem: format!(
                    "[signals.{}] has no topic, and this input is a log (the mapping's column applies to CSV inputs)",
                    sig.name
                ),
            });
        };
        let field = spec.field.clone().unwrap_or_default();
        let placeholder = format!("{{{}}}", sig.elem.word());
        let per_element = sig.elem != Elem::Base && topic_pattern.contains(&placeholder);
        let topic_list: Vec<(String, Option<usize>)> = if per_element {
            (0..sig.elements)
                .map(|e| {
                    (
                        topic_pattern.replace(&placeholder, &plan.log_name(sig.elem, e)),
                        Some(e),
                    )
                })
                .collect()
        } else {
            vec![(topic_pattern.clone(), None)]
        };
        for (topic, element) in topic_list {
            let channels: Vec<_> = reader.channels_on(&topic).cloned().collect();
            if channels.is_empty() {
                let mut known: Vec<String> =
                    reader.channels().iter().map(|c| c.topic.clone()).collect();
                known.sort();
                known.dedup();
                return Err(ImportError::MissingTopic {
                    file: file.clone(),
                    topic,
                    signal: sig.name.to_string(),
                    known: known.join(", "),
                });
            }
            let mut layout = None;
            for ch in &channels {
                let schema = Schema::parse(&ch.type_name, &ch.schema, ch.schema_encoding)
                    .map_err(|e| field_err(&file, &topic, &field, e.to_string()))?;
                let l = layout_in(&schema, &file, &topic, &field, sig, element)?;
                layout.get_or_insert(l);
                let entry = schemas.entry(ch.id).or_insert_with(|| {
                    let header = FieldPath::parse("header.stamp").ok().filter(|p| {
                        stamp == Stamp::Header
                            && matches!(
                                schema.resolve(p),
                                Ok(FieldKind::Primitive(msg::Primitive::Time(_)))
                            )
                    });
                    (schema, ch.message_encoding, header, Vec::new())
                });
                entry.3.push(sources.len());
            }
            let layout = layout.ok_or_else(|| field_err(&file, &topic, &field, "no channel"))?;
            let dest: Vec<usize> = match element {
                Some(e) => (e * sig.comps..(e + 1) * sig.comps).collect(),
                None => (0..sig.width()).collect(),
            };
            if !topics.contains(&topic) {
                topics.push(topic.clone());
            }
            sources.push(Source {
                signal: si,
                topic,
                field: field.clone(),
                layout,
                last: None,
                dest,
                names_seen: Vec::new(),
                positions: Vec::new(),
            });
        }
    }
    Ok(BoundLog {
        reader,
        sources,
        channels: schemas,
        topics,
    })
}

/// How signal `sig` (element `element` for a per-element topic) sits in messages of `schema`.
fn layout_in(
    schema: &Schema,
    file: &Path,
    topic: &str,
    field: &str,
    sig: &PlannedSignal,
    element: Option<usize>,
) -> Result<Layout, ImportError> {
    let order = sig.spec.order.unwrap_or_default();
    let parse = |t: &str| parse_path(file, topic, t);
    let (prefix, suffix) = match field.split_once("[]") {
        Some((p, s)) => (p.to_string(), Some(s.trim_start_matches('.').to_string())),
        None => (field.to_string(), None),
    };
    let is_array = suffix.is_some()
        || (sig.elem != Elem::Base
            && element.is_none()
            && matches!(schema.resolve(&parse(field)?), Ok(FieldKind::Array { .. })));
    if !is_array {
        if element.is_none() && sig.elem != Elem::Base {
            // A per-joint/per-foot signal from one topic must be an array (or `[]`).
            let kind = schema
                .resolve(&parse(field)?)
                .map_err(|e| field_err(file, topic, field, e.to_string()))?;
            return Err(field_err(
                file,
                topic,
                field,
                format!(
                    "is {kind:?}, not an array of one value per {}: name an array field, use `field[].name` for an array of messages, or put {{{}}} in the topic",
                    sig.elem.word(),
                    sig.elem.word()
                ),
            ));
        }
        let comps = components(schema, file, topic, "", field, sig.comps, order)?;
        return Ok(Layout::Single(
            comps.iter().map(|c| parse(c)).collect::<Result<_, _>>()?,
        ));
    }
    let suffix = suffix.unwrap_or_default();
    let array = parse(&prefix)?;
    match schema.resolve(&array) {
        Ok(FieldKind::Array { .. }) => {}
        Ok(other) => {
            return Err(field_err(
                file,
                topic,
                &prefix,
                format!("is {other:?}, not an array"),
            ))
        }
        Err(e) => return Err(field_err(file, topic, &prefix, e.to_string())),
    }
    let element_path = format!("{prefix}[0]");
    let comps = components(
        schema,
        file,
        topic,
        &element_path,
        &suffix,
        sig.comps,
        order,
    )?;
    let comps = comps.iter().map(|c| parse(c)).collect::<Result<_, _>>()?;
    let order = match (&sig.spec.names, &sig.listed) {
        (Some(names), _) => {
            let p = parse(names)?;
            match schema.resolve(&p) {
                Ok(FieldKind::Array { element, .. }) if element == "string" => {}
                Ok(other) => {
                    return Err(field_err(
                        file,
                        topic,
                        names,
                        format!("(names) is {other:?}, not an array of strings"),
                    ))
                }
                Err(e) => return Err(field_err(file, topic, names, e.to_string())),
            }
            Order::Names(p)
        }
        (None, Some(listed)) => {
            let mut pos = vec![0; sig.elements];
            for (i, e) in listed.iter().enumerate() {
                if let Some(e) = e {
                    pos[*e] = i;
                }
            }
            Order::Listed(pos)
        }
        (None, None) => {
            return Err(field_err(
                file,
                topic,
                field,
                format!(
                    "is an array: say which element is which {} with names = \"FIELD\" (a field of names in each message) or elements = [...] (the log's order)",
                    sig.elem.word()
                ),
            ))
        }
    };
    Ok(Layout::Array {
        array,
        comps,
        order,
    })
}

fn seconds(ns: i64) -> String {
    format!(
        "{}.{:09} s",
        ns.div_euclid(1_000_000_000),
        ns.rem_euclid(1_000_000_000)
    )
}

/// What [`stream`] hands each sample to: `(source, time in ns, values)`.
pub type SampleSink<'a> = dyn FnMut(usize, i64, &[f64]) -> Result<(), ImportError> + 'a;

/// Streams the log, filling each source's series (all of the file's mapped values in memory; see
/// [`stream`] for a bounded pass).
///
/// # Errors
/// As [`stream`].
pub fn read(
    log: BoundLog,
    plan: &Plan,
    signals: &[PlannedSignal],
    progress: &mut dyn Progress,
    done: &mut usize,
    total: usize,
    counts: &mut BTreeMap<String, u64>,
) -> Result<Vec<Read>, ImportError> {
    let mut reads = log.templates();
    stream(
        log,
        plan,
        signals,
        progress,
        done,
        total,
        counts,
        &mut |s, t, values| {
            let series = &mut reads[s].series;
            series.times.push(t);
            series.values.extend_from_slice(values);
            Ok(())
        },
    )?;
    Ok(reads)
}

/// Streams the log, handing each source's samples to `sink` as `(source, time in ns, values in
/// its dest order)`, sources numbered as [`BoundLog::templates`] lists them, each source's times
/// non-decreasing; the reader holds one chunk at a time.
///
/// # Errors
/// [`ImportError::Field`] for a value that is missing, not finite, or an array of the wrong
/// length; for names that do not match the robot; for times that go backwards; `sink`'s errors.
#[allow(clippy::too_many_arguments)]
pub fn stream(
    mut log: BoundLog,
    plan: &Plan,
    signals: &[PlannedSignal],
    progress: &mut dyn Progress,
    done: &mut usize,
    total: usize,
    counts: &mut BTreeMap<String, u64>,
    sink: &mut SampleSink,
) -> Result<(), ImportError> {
    let file: PathBuf = log.reader.path().to_path_buf();
    let topics: Vec<&str> = log.topics.iter().map(String::as_str).collect();
    let mut values = Vec::new();
    for item in log.reader.messages(Some(&topics))? {
        let m = item?;
        let Some((schema, encoding, header, source_ids)) = log.channels.get(&m.channel.id) else {
            continue;
        };
        *counts.entry(m.channel.topic.clone()).or_insert(0) += 1;
        *done += 1;
        if done.is_multiple_of(4096) {
            progress.update("reading messages", *done, total);
        }
        let topic = &m.channel.topic;
        let value = msg::decode(schema, *encoding, &m.data).map_err(|e| {
            field_err(
                &file,
                topic,
                "",
                format!("message at log time {}: {e}", seconds(m.log_time_ns as i64)),
            )
        })?;
        let t = match header {
            Some(p) => value
                .get_path(p)
                .and_then(Value::as_nanos)
                .ok_or_else(|| field_err(&file, topic, "header.stamp", "not a time"))?,
            None => i64::try_from(m.log_time_ns).unwrap_or(i64::MAX),
        };
        for &s in source_ids {
            let src = &mut log.sources[s];
            let sig = &signals[src.signal];
            values.clear();
            extract(&value, src, sig, plan, &file, t, &mut values)?;
            if let Some(last) = src.last {
                if t < last {
                    return Err(field_err(
                        &file,
                        topic,
                        if header.is_some() {
                            "header.stamp"
                        } else {
                            "(log time)"
                        },
                        format!(
                            "time goes backwards: a message at {} follows one at {}",
                            seconds(t),
                            seconds(last)
                        ),
                    ));
                }
            }
            src.last = Some(t);
            sink(s, t, &values)?;
        }
    }
    Ok(())
}

/// The values of one message for one source, in its `dest` order.
fn extract(
    value: &Value,
    src: &mut Source,
    sig: &PlannedSignal,
    plan: &Plan,
    file: &Path,
    t: i64,
    out: &mut Vec<f64>,
) -> Result<(), ImportError> {
    let at = || format!(" (message at {})", seconds(t));
    // `what` names the field in an error only, so it is made only then (this runs per value).
    let number = |v: Option<&Value>, what: &dyn Fn() -> String| -> Result<f64, ImportError> {
        let x = v.and_then(Value::as_f64).ok_or_else(|| {
            field_err(
                file,
                &src.topic,
                &what(),
                format!("missing or not a number{}", at()),
            )
        })?;
        if !x.is_finite() {
            return Err(field_err(
                file,
                &src.topic,
                &what(),
                format!("value {x} is not finite{}", at()),
            ));
        }
        Ok(x)
    };
    match &src.layout {
        Layout::Single(comps) => {
            for c in comps {
                out.push(number(value.get_path(c), &|| c.as_str().to_string())?);
            }
        }
        Layout::Array {
            array,
            comps,
            order,
        } => {
            let items = value
                .get_path(array)
                .and_then(Value::as_array)
                .ok_or_else(|| {
                    field_err(file, &src.topic, array.as_str(), format!("missing{}", at()))
                })?;
            let positions: &[usize] = match order {
                Order::Listed(p) => p,
                Order::Names(names_path) => {
                    let names = value
                        .get_path(names_path)
                        .and_then(Value::as_array)
                        .ok_or_else(|| {
                            field_err(
                                file,
                                &src.topic,
                                names_path.as_str(),
                                format!("missing{}", at()),
                            )
                        })?;
                    let same = names.len() == src.names_seen.len()
                        && names
                            .iter()
                            .zip(&src.names_seen)
                            .all(|(a, b)| a.as_str() == Some(b.as_str()));
                    if !same {
                        let seen: Vec<String> = names
                            .iter()
                            .map(|n| n.as_str().unwrap_or_default().to_string())
                            .collect();
                        let what = format!("topic {}: field {}{}", src.topic, names_path, at());
                        let listed = plan.match_list(
                            sig.elem,
                            seen.iter().map(String::as_str),
                            file,
                            &what,
                        )?;
                        let mut pos = vec![0; sig.elements];
                        for (i, e) in listed.iter().enumerate() {
                            if let Some(e) = e {
                                pos[*e] = i;
                            }
                        }
                        src.positions = pos;
                        src.names_seen = seen;
                    }
                    if items.len() != names.len() {
                        return Err(field_err(
                            file,
                            &src.topic,
                            array.as_str(),
                            format!(
                                "holds {} values and {} holds {} names{}",
                                items.len(),
                                names_path,
                                names.len(),
                                at()
                            ),
                        ));
                    }
                    &src.positions
                }
            };
            for &p in positions {
                let Some(item) = items.get(p) else {
                    return Err(field_err(
                        file,
                        &src.topic,
                        array.as_str(),
                        format!(
                            "holds {} elements, and the mapping reads element {p} ({} {}s){}",
                            items.len(),
                            sig.elements,
                            sig.elem.word(),
                            at()
                        ),
                    ));
                };
                for c in comps {
                    let what = || join(&format!("{array}[{p}]"), c.as_str());
                    out.push(number(item.get_path(c), &what)?);
                }
            }
        }
    }
    Ok(())
}
