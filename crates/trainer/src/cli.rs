//! The command line (the stable contract of docs/command-line.md).

use crate::commands;
use clap::{Parser, Subcommand};

/// MS-HGNN: morphological-symmetry-equivariant heterogeneous graph networks for legged robots.
#[derive(Debug, Parser)]
#[command(name = "mshgnn", version, about)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Kinematic tree, branches, classes and symmetry group of a robot.
    Robot(commands::robot::RobotArgs),
    /// The heterogeneous graph of a robot under a group.
    Graph(commands::graph::GraphArgs),
    /// Parameter count of an experiment's model.
    Params(commands::params::ParamsArgs),
    /// Check f(g.x) = g.f(x) for every group element on random inputs.
    CheckEquivariance(commands::check::CheckArgs),
    /// Detect a robot's symmetry group from its URDF alone and write its symmetry file.
    DetectSymmetry(commands::detect_symmetry::DetectArgs),
    /// Turn raw data files into a preprocessed store.
    Preprocess(commands::preprocess::PreprocessArgs),
    /// Turn a robot's own logs (ROS 1 bags, MCAP, CSV) into a preprocessed store through a
    /// mapping file.
    Import(commands::import::ImportArgs),
    /// Train an experiment.
    Train(commands::train::TrainArgs),
    /// Evaluate a checkpoint.
    Eval(commands::eval::EvalArgs),
    /// A trained run's predictions over logs or stores, in physical units, to CSV or .npz.
    Predict(commands::predict::PredictArgs),
    /// Write a trained graph network as an ONNX file.
    Export(commands::export::ExportArgs),
    /// The paper's tables and figures from finished runs and sweeps.
    Report(commands::report::ReportArgs),
    /// Train an experiment at every combination of seeds, training ratios and model sizes.
    Sweep(commands::sweep::SweepArgs),
    /// Training and inference speed on random data of an experiment's shapes.
    Bench(commands::bench::BenchArgs),
    /// Simulate a robot (stand, walk, trot, pace, bound, pronk; flat or rough ground) and write a
    /// .mat recording or a .bag, .mcap or .csv robot log (the extension picks the writer).
    Simulate(commands::simulate::SimulateArgs),
}

impl Cli {
    /// Runs the chosen subcommand.
    pub fn run(&self) -> anyhow::Result<()> {
        match &self.command {
            Command::Robot(a) => commands::robot::run(a),
            Command::Graph(a) => commands::graph::run(a),
            Command::Params(a) => commands::params::run(a),
            Command::CheckEquivariance(a) => commands::check::run(a),
            Command::DetectSymmetry(a) => commands::detect_symmetry::run(a),
            Command::Preprocess(a) => commands::preprocess::run(a),
            Command::Import(a) => commands::import::run(a),
            Command::Train(a) => commands::train::run(a),
            Command::Eval(a) => commands::eval::run(a),
            Command::Predict(a) => commands::predict::run(a),
            Command::Export(a) => commands::export::run(a),
            Command::Sweep(a) => commands::sweep::run(a),
            Command::Report(a) => commands::report::run(a),
            Command::Bench(a) => commands::bench::run(a),
            Command::Simulate(a) => commands::simulate::run(a),
        }
    }
}
