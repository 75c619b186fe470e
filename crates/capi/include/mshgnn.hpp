// mshgnn.hpp: a header-only C++17 wrapper over the C API in mshgnn.h (docs/bindings.md).
//
// mshgnn::Predictor owns one handle (RAII: freed by its destructor, movable, not copyable).
// Loading throws mshgnn::Error with the library's message. For a real-time loop, predict_into()
// neither throws nor allocates: it returns the MshgnnStatus and keeps the message in the object;
// predict() is the convenient form that throws and returns a new vector.
#ifndef MSHGNN_HPP
#define MSHGNN_HPP

#include "mshgnn.h"

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mshgnn {

// A failed load or prediction: the C API's message and status.
class Error : public std::runtime_error {
public:
    Error(const std::string &message, int status) : std::runtime_error(message), status_(status) {}
    // The MshgnnStatus of a failed prediction; MSHGNN_STATUS_BAD_ARGUMENT for a failed load.
    int status() const noexcept { return status_; }

private:
    int status_;
};

class Predictor {
public:
    // Loads a run folder (or a .bpk weights file inside one); throws Error naming the file.
    explicit Predictor(const std::string &path) : h_(mshgnn_load(path.c_str(), err_, sizeof err_)) {
        if (h_ == nullptr) {
            throw Error(err_, MSHGNN_STATUS_BAD_ARGUMENT);
        }
    }
    Predictor(const Predictor &) = delete;
    Predictor &operator=(const Predictor &) = delete;
    Predictor(Predictor &&other) noexcept : h_(std::exchange(other.h_, nullptr)) {}
    Predictor &operator=(Predictor &&other) noexcept {
        if (this != &other) {
            mshgnn_free(h_);
            h_ = std::exchange(other.h_, nullptr);
        }
        return *this;
    }
    ~Predictor() { mshgnn_free(h_); }

    // Time steps per window, columns per step, floats per window, floats per prediction.
    std::size_t history() const noexcept { return mshgnn_history(h_); }
    std::size_t width() const noexcept { return mshgnn_width(h_); }
    std::size_t window_len() const noexcept { return mshgnn_window_len(h_); }
    std::size_t n_out() const noexcept { return mshgnn_n_out(h_); }

    // One step's column names, in order (q.FL_HAA, ...).
    std::vector<std::string> input_columns() const { return strings(width(), mshgnn_input_column); }
    // The prediction's names, units and frames, in order.
    std::vector<std::string> output_columns() const { return strings(n_out(), mshgnn_output_column); }
    std::vector<std::string> output_units() const { return strings(n_out(), mshgnn_output_unit); }
    std::optional<std::string> output_frame(std::size_t i) const {
        const char *f = mshgnn_output_frame(h_, i);
        return f ? std::optional<std::string>(f) : std::nullopt;
    }

    // Predicts `batch` windows (batch * window_len() floats, time-major) into `out`
    // (batch * n_out() floats). Returns MSHGNN_STATUS_OK (0) or the negative status, with the
    // message in message(); never throws, and allocates nothing after the first call.
    int predict_into(const float *windows, std::size_t batch, float *out, std::size_t out_len) noexcept {
        return mshgnn_predict(h_, windows, batch, out, out_len, err_, sizeof err_);
    }

    // Predicts every window in `windows` (a multiple of window_len() floats); throws Error.
    std::vector<float> predict(const std::vector<float> &windows) {
        const std::size_t len = window_len();
        if (len == 0 || windows.empty() || windows.size() % len != 0) {
            throw Error("windows hold " + std::to_string(windows.size()) +
                            " floats, not a positive multiple of window_len " + std::to_string(len),
                        MSHGNN_STATUS_WRONG_LENGTH);
        }
        const std::size_t batch = windows.size() / len;
        std::vector<float> out(batch * n_out());
        const int rc = predict_into(windows.data(), batch, out.data(), out.size());
        if (rc != MSHGNN_STATUS_OK) {
            throw Error(err_, rc);
        }
        return out;
    }

    // The last failed predict_into()'s message.
    const char *message() const noexcept { return err_; }
    // The C handle, for calls this wrapper does not hold.
    MshgnnPredictor *get() noexcept { return h_; }

private:
    std::vector<std::string> strings(std::size_t n, const char *(*at)(const MshgnnPredictor *, std::size_t)) const {
        std::vector<std::string> v;
        v.reserve(n);
        for (std::size_t i = 0; i < n; i++) {
            const char *s = at(h_, i);
            v.emplace_back(s ? s : "");
        }
        return v;
    }

    // Declared first: members are initialised in this order, and the constructor's load
    // writes its message into err_.
    char err_[512] = {};
    MshgnnPredictor *h_;
};

}  // namespace mshgnn

#endif  // MSHGNN_HPP
