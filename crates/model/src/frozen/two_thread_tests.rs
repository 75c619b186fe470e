//! The two-thread path against the one-thread path, on plain-Rust weights (no Burn, so that these
//! tests run under Miri: `MIRIFLAGS=-Zmiri-disable-isolation cargo +nightly miri test -p
//! mshgnn-model --lib frozen`; the portable kernel is what Miri runs).

use super::{FrozenNet, Workspace};
use crate::channels::Channel;
use crate::hgnn::host::{DecoderMaps, HostWeights};
use crate::hgnn::network::random_windows;
use crate::hgnn::network::Network;
use crate::spec::{ModelKind, ModelSpec, Task, WindowNorm};
use mshgnn_morphology::Robot;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// A shipped robot by folder name.
fn robot(name: &str) -> Robot {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../configs/robots")
        .join(name)
        .join("symmetry.toml");
    Robot::from_symmetry_file(&p, None).unwrap_or_else(|e| panic!("{e}"))
}

/// A small MS-HGNN of `task` (or MI-HGNN), 2 layers, 3 steps of history.
fn spec(robot: &str, group: &str, task: Task, hidden: usize) -> ModelSpec {
    let com = task == Task::Com;
    ModelSpec {
        task,
        robot: robot.into(),
        kind: ModelKind::MsHgnn,
        group: Some(group.into()),
        inputs: if com {
            vec![Channel::JointPos, Channel::JointVel]
        } else {
            vec![
                Channel::ImuAcc,
                Channel::ImuOmega,
                Channel::JointPos,
                Channel::JointVel,
                Channel::FootPos,
                Channel::FootVel,
            ]
        },
        history: if com { 1 } else { 3 },
        hidden,
        layers: 2,
        grf_dims: 3,
        window_norm: if com {
            WindowNorm::None
        } else {
            WindowNorm::PerVector
        },
        paper_literal_encoder: false,
    }
}

/// Every head, a C3 net and an MI-HGNN (`wide`: the paper's width where a test needs several
/// panels to split; Miri gets narrow nets).
fn cases(wide: usize) -> Vec<(ModelSpec, &'static str)> {
    let mut mi = spec("a1", "c2", Task::Grf, wide);
    mi.kind = ModelKind::MiHgnn;
    vec![
        (
            spec("mini_cheetah", "k4", Task::Contact, wide),
            "mini_cheetah",
        ),
        // Width 20: a whole 16-column panel and a tail (AVX2) or a tail alone (AVX-512), so every
        // kernel has a split point; 16 would be one AVX2 panel with nothing to split.
        (spec("tripod", "c3", Task::Grf, 20), "tripod"),
        (spec("solo", "k4", Task::Com, 20), "solo"),
        (mi, "a1"),
    ]
}

/// The frozen net of `s` on random host weights, and `batch` random windows.
fn frozen(s: &ModelSpec, name: &str, batch: usize, seed: u64) -> (FrozenNet, Vec<Vec<f32>>) {
    let net = Network::new(s, &robot(name)).unwrap_or_else(|e| panic!("{e}"));
    let plan = Arc::new(net.core.plan(&net.topology));
    let weights = HostWeights::random(&plan, seed);
    let maps = DecoderMaps::new(&net.decoder);
    let frozen = FrozenNet::fold(&plan, &weights, &maps, &net.encoder).unwrap();
    (frozen, random_windows(&net, batch, seed))
}

fn one_thread(frozen: &FrozenNet, refs: &[&[f32]]) -> Vec<f32> {
    frozen
        .predict(refs, &mut Workspace::default())
        .unwrap()
        .to_vec()
}

#[test]
fn two_threads_give_bit_for_bit_the_prediction_of_one_on_host_weights() {
    // Miri interprets every spin of the meetings: there, the C3 and the K4 momentum nets at
    // batch 1 (both threads, every kind of step: messages on both sides, the base MLP).
    let (wide, batches): (usize, &[usize]) = if cfg!(miri) {
        (16, &[1])
    } else {
        (128, &[1, 3])
    };
    let all = cases(wide);
    let picked = all
        .iter()
        .filter(|(_, name)| !cfg!(miri) || ["tripod", "solo"].contains(name));
    for (s, name) in picked {
        for &batch in batches {
            let (frozen, windows) = frozen(s, name, batch, 5);
            assert!(frozen.0.split > 0, "{name}: nothing to split");
            let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
            let want = one_thread(&frozen, &refs);
            let mut ws = Workspace::with_threads(2).with_patience(Duration::MAX);
            for _ in 0..2 {
                assert_eq!(frozen.predict(&refs, &mut ws).unwrap(), &want[..], "{name}");
            }
        }
    }
}

#[test]
fn a_workspace_moved_while_its_helper_finishes_an_abandoned_call_still_answers() {
    // Under the old layout the helper read the node inputs through the headers stored inline in
    // the workspace: after the move below it would find the fresh workspace written over them.
    let pause = Duration::from_millis(if cfg!(miri) { 3000 } else { 50 });
    let (s, name) = (spec("solo", "k4", Task::Com, 20), "solo");
    let (frozen, windows) = frozen(&s, name, 2, 9);
    let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
    let want = one_thread(&frozen, &refs);
    let mut slot = vec![Workspace::with_threads(2).with_patience(Duration::from_millis(1))];
    assert_eq!(frozen.predict(&refs, &mut slot[0]).unwrap(), &want[..]);
    // The helper sleeps before it starts the next call, so the caller gives up on it at the
    // first meeting and returns while the helper has not yet read anything of the call.
    // (The first call may have been given up on too: a fresh helper thread can be slow to
    // start on a busy host.)
    slot[0].pause_helper_once(0, pause);
    let before = slot[0].solo_calls();
    let start = Instant::now();
    assert_eq!(frozen.predict(&refs, &mut slot[0]).unwrap(), &want[..]);
    assert!(
        slot[0].solo_calls() > before || start.elapsed() >= pause,
        "the call did not end on one thread"
    );
    // Move the workspace out and write a fresh one where it was.
    let mut ws = slot.pop().unwrap();
    slot.push(Workspace::with_threads(2));
    std::hint::black_box(&mut slot);
    // The helper wakes, runs its half of the abandoned call on its own buffers, and drops it.
    std::thread::sleep(pause * 2);
    for _ in 0..3 {
        assert_eq!(frozen.predict(&refs, &mut ws).unwrap(), &want[..]);
    }
    assert_eq!(frozen.predict(&refs, &mut slot[0]).unwrap(), &want[..]);
}

#[test]
#[cfg_attr(miri, ignore = "dozens of 50 ms pauses: minutes under Miri")]
fn a_late_helper_leaves_the_call_to_the_caller_with_the_same_answer_at_every_meeting() {
    // The helper sleeps `pause` before one meeting; the caller waits `patience` at most.
    let (pause, patience) = (Duration::from_millis(50), Duration::from_millis(2));
    // The MI-HGNN 128 wide: at 64 there is one AVX-512 panel and nothing to split.
    for (s, name) in cases(128) {
        let (frozen, windows) = frozen(&s, name, 2, 13);
        let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
        let want = one_thread(&frozen, &refs);
        let mut ws = Workspace::with_threads(2).with_patience(patience);
        assert_eq!(frozen.predict(&refs, &mut ws).unwrap(), &want[..]);
        // Ten clean two-thread calls in a row right before each paused one: the helper is awake
        // (the pause, not a slow wake-up, is what the caller gives up on), and the workspace has
        // paid off its lateness, so no one-thread spell is running.
        let warm = |ws: &mut Workspace| {
            let start = Instant::now();
            let mut clean = 0;
            while clean < 10 {
                assert!(
                    start.elapsed() < Duration::from_secs(20),
                    "{name}: never clean"
                );
                let before = ws.solo_calls();
                assert_eq!(frozen.predict(&refs, ws).unwrap(), &want[..]);
                clean = if ws.solo_calls() == before {
                    clean + 1
                } else {
                    0
                };
            }
        };
        // Before the call, the encoders' meeting, then one per layer, or three where the base
        // MLP runs: at least 1 + layers and at most 1 + 3 layers meetings.
        let layers = s.layers as u32;
        for meeting in 0..=1 + 3 * layers {
            warm(&mut ws);
            let before = ws.solo_calls();
            ws.pause_helper_once(meeting, pause);
            // The helper's pause starts after this instant and it cannot arrive at the meeting
            // before the pause ends, so whatever ends before `start + pause` ends without it.
            let start = Instant::now();
            let got = frozen.predict(&refs, &mut ws).unwrap().to_vec();
            assert_eq!(got, want, "{name}: helper late at meeting {meeting}");
            let abandoned = ws.solo_calls() > before;
            // On a crowded host the caller itself may reach the meeting after the pause.
            assert!(
                abandoned || meeting > 1 + layers || start.elapsed() >= pause,
                "{name}: meeting {meeting}"
            );
            if abandoned {
                // The helper still sleeps in the abandoned call: the next call runs alone.
                let before = ws.solo_calls();
                assert_eq!(frozen.predict(&refs, &mut ws).unwrap(), &want[..]);
                assert!(
                    ws.solo_calls() > before || start.elapsed() >= pause,
                    "{name}: while the helper sleeps"
                );
                std::thread::sleep(pause);
            }
        }
        // Back on two threads, and dropping the FrozenNet and the workspace leaves no dangling
        // helper: the abandoned call holds its own reference to the weights.
        ws.pause_helper_once(1, pause);
        assert_eq!(frozen.predict(&refs, &mut ws).unwrap(), &want[..]);
        drop(frozen);
        drop(ws);
    }
}
