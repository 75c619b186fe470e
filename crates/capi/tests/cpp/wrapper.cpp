// The C++ wrapper (mshgnn.hpp) against the library: a failed load throws with the message, a
// moved-from predictor holds no handle, predict() and predict_into() agree, and wrong lengths
// give MSHGNN_STATUS_WRONG_LENGTH. Prints what tests/it/c_program.rs checks.
// Usage: wrapper RUN_FOLDER MISSING_PATH
#include "mshgnn.hpp"

#include <cstdio>
#include <vector>

int main(int argc, char **argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s RUN_FOLDER MISSING_PATH\n", argv[0]);
        return 2;
    }
    try {
        mshgnn::Predictor missing(argv[2]);
        std::puts("a missing folder loaded");
        return 1;
    } catch (const mshgnn::Error &e) {
        std::printf("load error %d: %s\n", e.status(), e.what());
    }
    mshgnn::Predictor first(argv[1]);
    mshgnn::Predictor net(std::move(first));
    std::printf("moved-from window_len %zu\n", first.window_len());
    const std::size_t batch = 2, len = net.window_len(), n_out = net.n_out();
    std::vector<float> windows(batch * len);
    for (std::size_t i = 0; i < windows.size(); i++) {
        windows[i] = 0.01f * static_cast<float>(i % 97) - 0.4f;
    }
    const std::vector<float> y = net.predict(windows);
    std::vector<float> z(batch * n_out);
    const int rc = net.predict_into(windows.data(), batch, z.data(), z.size());
    std::printf("predict_into %d, equal %d\n", rc, static_cast<int>(y == z));
    for (float v : y) {
        std::printf("%.9g\n", v);
    }
    try {
        net.predict(std::vector<float>(len + 1));
        std::puts("a wrong length predicted");
        return 1;
    } catch (const mshgnn::Error &e) {
        std::printf("wrong length %d: %s\n", e.status(), e.what());
    }
    const int short_rc = net.predict_into(windows.data(), batch, z.data(), z.size() - 1);
    std::printf("short out %d: %s\n", short_rc, net.message());
    const auto frame = net.output_frame(0);
    std::printf("first output %s [%s] %s\n", net.output_columns()[0].c_str(), net.output_units()[0].c_str(),
                frame ? frame->c_str() : "-");
    return 0;
}
