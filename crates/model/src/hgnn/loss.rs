//! Training losses of the three task heads, on decoded outputs.

use crate::hgnn::model::ModelOutput;
use crate::spec::Task;
use burn::tensor::activation::log_softmax;
use burn::tensor::{Int, Tensor, TensorData};

/// The loss of one batch.
///
/// - contact: cross-entropy of the 2 logits per foot against 0/1 labels `[batch, n_feet]`;
/// - grf: mean squared error of the prediction `[batch, n_feet * dims]`;
/// - com: the mean over base nodes of each node's decoded MSE against `[batch, 6]`, as the
///   reference trains it (docs/architecture.md).
///
/// A model that predicts the joint contact state (`output.states`, the CNNs) is trained with the
/// cross-entropy over the `2^feet` states against the state of the labels (bit `f` set when
/// foot `f` is in contact), as the reference trains its CNN.
pub fn task_loss(task: Task, output: &ModelOutput, targets: Tensor<2>) -> Tensor<1> {
    if let (Task::Contact, Some(states)) = (task, &output.states) {
        let [batch, n] = states.dims();
        let feet = targets.dims()[1];
        let device = targets.device();
        let powers: Vec<f32> = (0..feet).map(|f| (1u32 << f) as f32).collect();
        let powers = Tensor::<2>::from_data(TensorData::new(powers, [feet, 1]), &device);
        let state: Tensor<1, Int> = targets.matmul(powers).round().int().reshape([batch]);
        let onehot: Tensor<2> = state.one_hot::<2>(n).float();
        return (log_softmax(states.clone(), 1) * onehot).sum().neg() / (batch as f32);
    }
    match task {
        Task::Contact => {
            let [batch, n_out] = output.prediction.dims();
            let logits = output.prediction.clone().reshape([batch * n_out / 2, 2]);
            let y = targets.reshape([batch * n_out / 2, 1]);
            let onehot = Tensor::cat(vec![y.clone().neg() + 1.0, y], 1);
            (log_softmax(logits, 1) * onehot).sum().neg() / ((batch * n_out / 2) as f32)
        }
        Task::Grf => (output.prediction.clone() - targets).powi_scalar(2).mean(),
        Task::Com => (output.instances.clone() - targets.unsqueeze_dim::<3>(1))
            .powi_scalar(2)
            .mean(),
    }
}
