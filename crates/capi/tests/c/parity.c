/* Loads a run folder through the C API, prints its sizes and columns, predicts the windows of a
 * binary file and writes the predictions as raw floats: tests/it/c_program.rs compares them with
 * the Rust Predictor's. Usage: parity RUN WINDOWS.f32 BATCH OUT.f32 */
#include "mshgnn.h"

#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv) {
    if (argc != 5) {
        fprintf(stderr, "usage: parity RUN WINDOWS.f32 BATCH OUT.f32\n");
        return 2;
    }
    char err[512];
    MshgnnPredictor *h = mshgnn_load(argv[1], err, sizeof err);
    if (h == NULL) {
        fprintf(stderr, "load: %s\n", err);
        return 1;
    }
    size_t batch = (size_t)strtoul(argv[3], NULL, 10);
    size_t window_len = mshgnn_window_len(h), n_out = mshgnn_n_out(h);
    printf("history %zu\nwidth %zu\nwindow_len %zu\nn_out %zu\n", mshgnn_history(h),
           mshgnn_width(h), window_len, n_out);
    for (size_t i = 0; i < mshgnn_width(h); i++) {
        printf("input %s\n", mshgnn_input_column(h, i));
    }
    for (size_t i = 0; i < n_out; i++) {
        const char *frame = mshgnn_output_frame(h, i);
        printf("output %s [%s] %s\n", mshgnn_output_column(h, i), mshgnn_output_unit(h, i),
               frame ? frame : "-");
    }
    float *windows = malloc(batch * window_len * sizeof(float));
    float *out = malloc(batch * n_out * sizeof(float));
    FILE *in = fopen(argv[2], "rb");
    if (windows == NULL || out == NULL || in == NULL ||
        fread(windows, sizeof(float), batch * window_len, in) != batch * window_len) {
        fprintf(stderr, "cannot read %s\n", argv[2]);
        return 1;
    }
    fclose(in);
    int rc = mshgnn_predict(h, windows, batch, out, batch * n_out, err, sizeof err);
    if (rc != MSHGNN_STATUS_OK) {
        fprintf(stderr, "predict: %d: %s\n", rc, err);
        return 1;
    }
    FILE *o = fopen(argv[4], "wb");
    if (o == NULL || fwrite(out, sizeof(float), batch * n_out, o) != batch * n_out) {
        fprintf(stderr, "cannot write %s\n", argv[4]);
        return 1;
    }
    fclose(o);
    free(windows);
    free(out);
    mshgnn_free(h);
    return 0;
}
