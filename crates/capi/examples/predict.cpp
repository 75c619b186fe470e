// A control loop on the mshgnn C API: load a trained run folder once, then each tick fill one
// window from the robot's state and predict it. Times every call (std::chrono::steady_clock)
// and prints the median and 99th percentile latency at the end.
//
// Build (docs/bindings.md):
//   g++ -std=c++17 -O2 -I crates/capi/include crates/capi/examples/predict.cpp
//       -L target/release -lmshgnn_capi -Wl,-rpath,$PWD/target/release -o predict
// Run:  ./predict RUN_FOLDER [TICKS]
#include "mshgnn.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

int main(int argc, char **argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s RUN_FOLDER [TICKS]\n", argv[0]);
        return 2;
    }
    const long ticks = argc > 2 ? std::strtol(argv[2], nullptr, 10) : 1000;
    char err[512];
    // Load once, before the loop: the handle owns the network and every buffer it runs on.
    std::unique_ptr<MshgnnPredictor, decltype(&mshgnn_free)> h(mshgnn_load(argv[1], err, sizeof err),
                                                               &mshgnn_free);
    if (!h) {
        std::fprintf(stderr, "%s\n", err);
        return 1;
    }
    const size_t history = mshgnn_history(h.get()), width = mshgnn_width(h.get());
    const size_t n_out = mshgnn_n_out(h.get());
    // One window, [history, width] time-major, in the columns' physical units.
    std::vector<float> window(history * width, 0.0f), out(n_out, 0.0f);
    std::vector<double> micros;
    micros.reserve(ticks > 0 ? static_cast<size_t>(ticks) : 0);
    for (long t = 0; t < ticks; t++) {
        // Stand-in for the robot's state: shift the window one step, write the newest row.
        std::copy(window.begin() + width, window.end(), window.begin());
        for (size_t c = 0; c < width; c++) {
            window[(history - 1) * width + c] = 0.5f * std::sin(0.01f * t + 0.3f * c);
        }
        const auto start = std::chrono::steady_clock::now();
        const int rc = mshgnn_predict(h.get(), window.data(), 1, out.data(), out.size(), err, sizeof err);
        const auto stop = std::chrono::steady_clock::now();
        if (rc != MSHGNN_STATUS_OK) {
            std::fprintf(stderr, "tick %ld: %s (%d)\n", t, err, rc);
            return 1;
        }
        micros.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
    }
    for (size_t i = 0; i < n_out; i++) {
        std::printf("%s = %g %s\n", mshgnn_output_column(h.get(), i), out[i], mshgnn_output_unit(h.get(), i));
    }
    if (!micros.empty()) {
        std::sort(micros.begin(), micros.end());
        const auto at = [&](double q) { return micros[static_cast<size_t>(q * (micros.size() - 1))]; };
        std::printf("ticks %zu: p50 %.1f us, p99 %.1f us per mshgnn_predict\n", micros.size(), at(0.5), at(0.99));
    }
    return 0;
}
