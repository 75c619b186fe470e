//! The library's own vocabulary: gaits and terrains parse from their names with a typed error, and
//! out-of-range options are refused naming the field (not a command-line flag), before anything runs.

use crate::load_robot;
use mshgnn_sim::{simulate, Gait, SimError, SimOptions, Terrain, GAITS, TERRAINS};

#[test]
fn gaits_and_terrains_parse_from_their_names() {
    for g in GAITS {
        assert_eq!(g.to_string().parse::<Gait>().unwrap(), g);
    }
    for t in TERRAINS {
        assert_eq!(t.to_string().parse::<Terrain>().unwrap(), t);
    }
    let e = "hilly".parse::<Terrain>().unwrap_err();
    assert!(matches!(&e, SimError::UnknownTerrain { name, .. } if name == "hilly"));
    assert_eq!(
        e.to_string(),
        "unknown terrain hilly (terrains: flat, rough)"
    );
}

#[test]
fn bad_options_name_their_field_not_a_flag() {
    let robot = load_robot("mini_cheetah", None).unwrap();
    let base = SimOptions {
        gait: Gait::Trot,
        seconds: 0.01,
        ..SimOptions::default()
    };
    let cases = [
        (
            "seconds",
            SimOptions {
                seconds: -1.0,
                ..base
            },
        ),
        (
            "seconds",
            SimOptions {
                seconds: f64::NAN,
                ..base
            },
        ),
        (
            "seconds",
            SimOptions {
                seconds: 4000.0,
                ..base
            },
        ),
        (
            "friction",
            SimOptions {
                friction: 0.0,
                ..base
            },
        ),
        (
            "speed",
            SimOptions {
                speed: f64::INFINITY,
                ..base
            },
        ),
        ("turn", SimOptions { turn: -3.5, ..base }),
        (
            "phase",
            SimOptions {
                phase: f64::NAN,
                ..base
            },
        ),
        (
            "yaw_jitter",
            SimOptions {
                yaw_jitter: f64::INFINITY,
                ..base
            },
        ),
    ];
    for (want, options) in cases {
        let e = simulate(&robot, &options).unwrap_err();
        let SimError::InvalidOption { field, .. } = &e else {
            panic!("{want}: {e}");
        };
        assert_eq!(*field, want);
        let msg = e.to_string();
        assert!(msg.starts_with(&format!("{want} = ")), "{msg}");
        assert!(!msg.contains("--"), "{msg}");
        assert_eq!(options.validate().unwrap_err().to_string(), msg);
    }
    assert_eq!(
        SimOptions {
            seconds: 1e-9,
            ..base
        }
        .validate()
        .map_err(|e| e.to_string()),
        Ok(())
    );
    assert_eq!(
        SimOptions {
            seconds: -1.0,
            ..base
        }
        .validate()
        .unwrap_err()
        .to_string(),
        "seconds = -1: must be positive"
    );
}
