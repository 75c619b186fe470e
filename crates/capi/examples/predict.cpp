// A control loop on the mshgnn C++ wrapper (mshgnn.hpp over the C API): load a trained run
// folder once, then each tick shift the window, write the newest row of the robot's state and
// predict it. Prints the last tick's prediction and the median and 99th percentile latency.
//
// Build (docs/bindings.md):
//   cargo build --release -p mshgnn-capi
//   g++ -std=c++17 -O2 -I crates/capi/include crates/capi/examples/predict.cpp
//       -L target/release -lmshgnn_capi -Wl,-rpath,$PWD/target/release -o predict
// Run:  ./predict RUN_FOLDER [TICKS]
#include "mshgnn.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

// Stand-in for the robot's state at tick t, column c: values in [-0.5, 0.5) computed exactly
// (an integer, one product, one difference), so a test can feed Rust the same windows.
static float state(long t, std::size_t c) {
    return 0.001f * static_cast<float>((t * 7 + static_cast<long>(c) * 13) % 1000) - 0.5f;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s RUN_FOLDER [TICKS]\n", argv[0]);
        return 2;
    }
    const long ticks = argc > 2 ? std::strtol(argv[2], nullptr, 10) : 1000;
    try {
        // Load once, before the loop: the handle owns the network and every buffer it runs on.
        mshgnn::Predictor net(argv[1]);
        const std::size_t history = net.history(), width = net.width();
        // One window, [history, width] time-major, in the columns' physical units.
        std::vector<float> window(history * width, 0.0f), out(net.n_out(), 0.0f);
        std::vector<double> micros;
        micros.reserve(ticks > 0 ? static_cast<std::size_t>(ticks) : 0);
        for (long t = 0; t < ticks; t++) {
            std::copy(window.begin() + width, window.end(), window.begin());
            for (std::size_t c = 0; c < width; c++) {
                window[(history - 1) * width + c] = state(t, c);
            }
            // predict_into neither throws nor allocates: the loop's path.
            const auto start = std::chrono::steady_clock::now();
            const int rc = net.predict_into(window.data(), 1, out.data(), out.size());
            const auto stop = std::chrono::steady_clock::now();
            if (rc != MSHGNN_STATUS_OK) {
                std::fprintf(stderr, "tick %ld: %s (%d)\n", t, net.message(), rc);
                return 1;
            }
            micros.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
        }
        const auto names = net.output_columns(), units = net.output_units();
        for (std::size_t i = 0; i < out.size(); i++) {
            // %.9g: nine significant digits give a float back exactly.
            std::printf("%s = %.9g %s\n", names[i].c_str(), out[i], units[i].c_str());
        }
        if (!micros.empty()) {
            std::sort(micros.begin(), micros.end());
            const auto at = [&](double q) { return micros[static_cast<std::size_t>(q * (micros.size() - 1))]; };
            std::printf("ticks %zu: p50 %.1f us, p99 %.1f us per predict\n", micros.size(), at(0.5), at(0.99));
        }
    } catch (const mshgnn::Error &e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
