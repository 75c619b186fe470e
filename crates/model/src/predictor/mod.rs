//! Predictions in physical units, whatever the model kind: a loaded run folder's network with
//! its training standardisation wrapped around it, and names and units for every number it
//! gives. The one description of "what a prediction is" that `mshgnn predict`, the ONNX export's
//! metadata and the C and Python bindings read.

mod columns;
mod heads;
mod run;

pub use columns::{input_columns, output_columns, OutputColumn, Unit};
pub use heads::{contact_from_pairs, contact_from_states};
pub use run::Predictor;
