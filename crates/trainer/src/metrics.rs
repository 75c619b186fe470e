//! The paper's metrics: contact F1 per leg, legs-average F1 and 16-state accuracy; GRF RMSE;
//! momentum cosine similarities and MSE.

//!
//! Each task's metrics are one type ([`Metrics`]); their `Serialize` gives the keys and values of
//! `mshgnn eval --json` (the command line's contract), so code reads fields and only output
//! speaks JSON.

use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};
use serde::ser::{Serialize, SerializeMap, Serializer};

/// Values by name (foot or sequence), in order; serialised as one JSON object.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ByName(pub Vec<(String, f64)>);

impl ByName {
    /// The value of `name` (the last one, as the JSON object keeps).
    pub fn get(&self, name: &str) -> Option<f64> {
        self.0
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .map(|(_, v)| *v)
    }
}

impl Serialize for ByName {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (name, value) in &self.0 {
            map.serialize_entry(name, value)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for ByName {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct InOrder;
        impl<'de> Visitor<'de> for InOrder {
            type Value = ByName;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("an object of numbers by name")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<ByName, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = map.next_entry::<String, f64>()? {
                    out.push((k, v));
                }
                Ok(ByName(out))
            }
        }
        d.deserialize_map(InOrder)
    }
}

/// Contact detection: F1 per leg, legs-average F1, all-feet state accuracy.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactMetrics {
    /// F1 per foot, by foot name (positive = contact).
    pub f1_per_leg: ByName,
    /// Mean of the per-leg F1.
    pub f1_avg: f64,
    /// Fraction of samples with every foot right (16-state accuracy for 4 feet).
    pub state_acc: f64,
    /// Mean task loss.
    pub loss: f64,
}

/// Ground reaction forces: RMSE over everything and per sequence.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GrfMetrics {
    /// RMSE over all values.
    pub rmse: f64,
    /// RMSE of each sequence, by name.
    pub rmse_per_sequence: ByName,
    /// Mean task loss.
    pub loss: f64,
}

/// Centroidal momentum: mean cosine similarity of the linear and angular parts (physical units),
/// MSE (standardised units).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ComMetrics {
    /// Mean cosine similarity of linear momentum.
    pub lin_cos: f64,
    /// Mean cosine similarity of angular momentum.
    pub ang_cos: f64,
    /// MSE of the standardised targets.
    pub mse: f64,
    /// Mean task loss.
    pub loss: f64,
    /// The same quantities as the reference computes them, on every base node's output rather
    /// than their average (absent in results written before they were added).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<ReferenceComMetrics>,
}

/// Momentum metrics as the reference's training code computes them (lunarlab-gatech/MorphSym-HGNN,
/// `gnnLightning_com.py`): every base node's output is compared with the target repeated once per
/// base node. The MSE is over all of them in standardised units; each cosine is of one sample's
/// un-standardised linear (or angular) parts of all base nodes, concatenated, against the repeated
/// target, averaged over samples. (The reference accumulates `CosineEmbeddingLoss`, one minus
/// this cosine; the paper reports the similarity.) With one base node (MI-HGNN) they equal
/// [`ComMetrics`]' own figures.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ReferenceComMetrics {
    /// Mean cosine similarity of the concatenated linear parts.
    pub lin_cos: f64,
    /// Mean cosine similarity of the concatenated angular parts.
    pub ang_cos: f64,
    /// MSE over every base node's output, standardised.
    pub mse: f64,
}

/// [`ReferenceComMetrics`] of base-node outputs `instances` (`[n, nodes, 6]`, standardised, each
/// carried onto the physical frame by the decoder) against `truth` (`[n, 6]`, standardised);
/// `unstandardise` undoes the standardisation of one 6-vector row at a time.
pub fn reference_com_metrics(
    instances: &[f32],
    nodes: usize,
    truth: &[f32],
    unstandardise: impl Fn(&mut [f32]),
) -> ReferenceComMetrics {
    let n = truth.len() / 6;
    let nodes = nodes.max(1);
    let mut squared = 0.0;
    let (mut lin, mut ang) = (0.0, 0.0);
    for i in 0..n {
        let mut t = truth[i * 6..(i + 1) * 6].to_vec();
        let mut dots = [0.0f64; 2];
        let mut norms = [0.0f64; 2];
        let mut p_all = instances[i * nodes * 6..(i + 1) * nodes * 6].to_vec();
        for p in p_all.chunks(6) {
            for (a, b) in p.iter().zip(&t) {
                squared += (f64::from(*a) - f64::from(*b)).powi(2);
            }
        }
        unstandardise(&mut t);
        for p in p_all.chunks_mut(6) {
            unstandardise(p);
            for part in 0..2 {
                for c in 3 * part..3 * part + 3 {
                    dots[part] += f64::from(p[c]) * f64::from(t[c]);
                    norms[part] += f64::from(p[c]).powi(2);
                }
            }
        }
        let cos = |part: usize| {
            let nt: f64 = t[3 * part..3 * part + 3]
                .iter()
                .map(|v| f64::from(*v).powi(2))
                .sum::<f64>()
                * nodes as f64;
            let d = (norms[part] * nt).sqrt();
            if d > 0.0 {
                dots[part] / d
            } else {
                0.0
            }
        };
        lin += cos(0);
        ang += cos(1);
    }
    let n_f = n.max(1) as f64;
    ReferenceComMetrics {
        lin_cos: lin / n_f,
        ang_cos: ang / n_f,
        mse: squared / (n_f * nodes as f64 * 6.0),
    }
}

/// The paper's metrics of one task.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(untagged)]
pub enum Metrics {
    /// Contact detection.
    Contact(ContactMetrics),
    /// Ground reaction forces.
    Grf(GrfMetrics),
    /// Centroidal momentum.
    Com(ComMetrics),
}

impl Metrics {
    /// The metric shown per epoch: legs-average F1, RMSE, or angular cosine.
    pub fn primary(&self) -> f64 {
        match self {
            Self::Contact(m) => m.f1_avg,
            Self::Grf(m) => m.rmse,
            Self::Com(m) => m.ang_cos,
        }
    }

    /// The mean task loss.
    pub fn loss(&self) -> f64 {
        match self {
            Self::Contact(m) => m.loss,
            Self::Grf(m) => m.loss,
            Self::Com(m) => m.loss,
        }
    }
}

/// Contact counts turned into F1 per foot and state accuracy (no names, no loss).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactScores {
    /// F1 per foot (positive = contact).
    pub f1_per_leg: Vec<f64>,
    /// Mean of the per-leg F1.
    pub f1_avg: f64,
    /// Fraction of samples with every foot right (16-state accuracy for 4 feet).
    pub state_acc: f64,
}

/// Computes contact scores from logits `[n, feet * 2]` and labels `[n, feet]`.
pub fn contact_metrics(logits: &[f32], labels: &[f32], feet: usize) -> ContactScores {
    let n = labels.len() / feet.max(1);
    let mut tp = vec![0usize; feet];
    let mut fp = vec![0usize; feet];
    let mut fneg = vec![0usize; feet];
    let mut all_right = 0usize;
    for i in 0..n {
        let mut right = true;
        for f in 0..feet {
            let pred = logits[(i * feet + f) * 2 + 1] > logits[(i * feet + f) * 2];
            let truth = labels[i * feet + f] > 0.5;
            match (pred, truth) {
                (true, true) => tp[f] += 1,
                (true, false) => fp[f] += 1,
                (false, true) => fneg[f] += 1,
                _ => {}
            }
            right &= pred == truth;
        }
        all_right += usize::from(right);
    }
    let f1_per_leg: Vec<f64> = (0..feet)
        .map(|f| {
            let d = 2 * tp[f] + fp[f] + fneg[f];
            if d == 0 {
                1.0
            } else {
                2.0 * tp[f] as f64 / d as f64
            }
        })
        .collect();
    let f1_avg = f1_per_leg.iter().sum::<f64>() / feet.max(1) as f64;
    ContactScores {
        f1_per_leg,
        f1_avg,
        state_acc: all_right as f64 / n.max(1) as f64,
    }
}

/// Root mean squared error over all values.
pub fn rmse(pred: &[f32], truth: &[f32]) -> f64 {
    let s: f64 = pred
        .iter()
        .zip(truth)
        .map(|(p, t)| (f64::from(*p) - f64::from(*t)).powi(2))
        .sum();
    (s / truth.len().max(1) as f64).sqrt()
}

/// Mean squared error over all values.
pub fn mse(pred: &[f32], truth: &[f32]) -> f64 {
    rmse(pred, truth).powi(2)
}

/// Mean over samples of the cosine similarity of 3-vector blocks starting at column `at` of rows
/// of `width` values.
pub fn mean_cosine(pred: &[f32], truth: &[f32], width: usize, at: usize) -> f64 {
    let n = truth.len() / width;
    let mut total = 0.0;
    for i in 0..n {
        let p = &pred[i * width + at..i * width + at + 3];
        let t = &truth[i * width + at..i * width + at + 3];
        let dot: f64 = p
            .iter()
            .zip(t)
            .map(|(a, b)| f64::from(*a) * f64::from(*b))
            .sum();
        let np: f64 = p.iter().map(|a| f64::from(*a).powi(2)).sum::<f64>().sqrt();
        let nt: f64 = t.iter().map(|a| f64::from(*a).powi(2)).sum::<f64>().sqrt();
        total += if np > 0.0 && nt > 0.0 {
            dot / (np * nt)
        } else {
            0.0
        };
    }
    total / n.max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contact_f1_and_state_accuracy_match_hand_counts() {
        // Two feet, three samples. Foot 0: predictions 1,1,0 vs truth 1,0,0 -> tp 1 fp 1 fn 0.
        let logits = [0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0, 0.0];
        let labels = [1.0, 0.0, 0.0, 1.0, 0.0, 0.0];
        let m = contact_metrics(&logits, &labels, 2);
        assert!((m.f1_per_leg[0] - 2.0 / 3.0).abs() < 1e-12);
        // Foot 1: predictions 0,1,0 vs truth 0,1,0 -> perfect.
        assert!((m.f1_per_leg[1] - 1.0).abs() < 1e-12);
        assert!((m.state_acc - 2.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn metrics_serialise_to_evals_json_keys() {
        let contact = Metrics::Contact(ContactMetrics {
            f1_per_leg: ByName(vec![("RF".into(), 0.5), ("LF".into(), f64::NAN)]),
            f1_avg: 0.25,
            state_acc: 0.75,
            loss: 1.5,
        });
        assert_eq!(
            serde_json::to_value(&contact).unwrap(),
            serde_json::json!({
                "f1_per_leg": {"RF": 0.5, "LF": null},
                "f1_avg": 0.25,
                "state_acc": 0.75,
                "loss": 1.5,
            })
        );
        assert_eq!((contact.primary(), contact.loss()), (0.25, 1.5));
        let grf = Metrics::Grf(GrfMetrics {
            rmse: 2.0,
            rmse_per_sequence: ByName(vec![("a".into(), 1.0), ("b".into(), 3.0)]),
            loss: 4.0,
        });
        assert_eq!(
            serde_json::to_value(&grf).unwrap(),
            serde_json::json!({"rmse": 2.0, "rmse_per_sequence": {"a": 1.0, "b": 3.0}, "loss": 4.0})
        );
        assert_eq!(grf.primary(), 2.0);
        let com = Metrics::Com(ComMetrics {
            lin_cos: 0.1,
            ang_cos: 0.2,
            mse: 0.3,
            loss: 0.4,
            reference: None,
        });
        assert_eq!(
            serde_json::to_value(&com).unwrap(),
            serde_json::json!({"lin_cos": 0.1, "ang_cos": 0.2, "mse": 0.3, "loss": 0.4})
        );
        assert_eq!(com.primary(), 0.2);
    }

    #[test]
    fn reference_metrics_concatenate_base_nodes_and_equal_ours_with_one_node() {
        // Two samples, two base nodes; standardisation x * 2 + 1.
        let unstd = |x: &mut [f32]| x.iter_mut().for_each(|v| *v = *v * 2.0 + 1.0);
        let truth = [0.5, 0.0, 0.0, 0.0, 0.5, 0.0, 1.0, 1.0, -0.5, -0.5, 0.0, 0.0];
        // Sample 0: node 0 exact, node 1 off by +1 in every component.
        // Sample 1: both nodes exact.
        let mut inst = Vec::new();
        inst.extend_from_slice(&truth[..6]);
        inst.extend(truth[..6].iter().map(|v| v + 1.0));
        inst.extend_from_slice(&truth[6..]);
        inst.extend_from_slice(&truth[6..]);
        let r = reference_com_metrics(&inst, 2, &truth, unstd);
        assert!((r.mse - 6.0 / 24.0).abs() < 1e-12, "{r:?}");
        // Sample 0 linear, un-standardised: truth (2, 1, 1), node 1 (4, 3, 3).
        let t = [2.0f64, 1.0, 1.0];
        let q = [4.0f64, 3.0, 3.0];
        let dot = t.iter().map(|v| v * v).sum::<f64>()
            + t.iter().zip(&q).map(|(a, b)| a * b).sum::<f64>();
        let np =
            (t.iter().map(|v| v * v).sum::<f64>() + q.iter().map(|v| v * v).sum::<f64>()).sqrt();
        let nt = (2.0 * t.iter().map(|v| v * v).sum::<f64>()).sqrt();
        let expected_lin = (dot / (np * nt) + 1.0) / 2.0;
        assert!(
            (r.lin_cos - expected_lin).abs() < 1e-6,
            "{} vs {expected_lin}",
            r.lin_cos
        );
        assert!(r.lin_cos < 1.0);
        // One node: the reference's figures are ours.
        let one = reference_com_metrics(&inst[..6], 1, &truth[..6], unstd);
        let (mut p, mut tt) = (inst[..6].to_vec(), truth[..6].to_vec());
        unstd(&mut p);
        unstd(&mut tt);
        assert!((one.lin_cos - mean_cosine(&p, &tt, 6, 0)).abs() < 1e-12);
        assert!((one.ang_cos - mean_cosine(&p, &tt, 6, 3)).abs() < 1e-12);
        assert!((one.mse - mse(&inst[..6], &truth[..6])).abs() < 1e-12);
    }

    #[test]
    fn cosine_of_parallel_and_opposite_vectors() {
        let t = [1.0, 0.0, 0.0, 0.0, 2.0, 0.0];
        let p = [2.0, 0.0, 0.0, 0.0, -1.0, 0.0];
        assert!((mean_cosine(&p, &t, 3, 0) - 0.0).abs() < 1e-12);
        assert!((rmse(&[1.0, 3.0], &[1.0, 1.0]) - 2f64.sqrt()).abs() < 1e-12);
    }
}
