/* Cross-platform FMI 2.0 Co-Simulation driver for the win64 check
 * (tests/win64/run_wine_test.sh) and the aarch64-linux check
 * (tests/aarch64/run_qemu_test.sh). The same source builds natively (gcc,
 * dlopen), for Windows (x86_64-w64-mingw32-gcc -static, LoadLibrary /
 * GetProcAddress) and for ARM Linux (aarch64-linux-gnu-gcc), so every
 * platform's binary is driven through identical calls and the outputs can be
 * compared number for number.
 *
 * It instantiates the FMU, runs setupExperiment and initialisation, takes
 * 2000 fmi2DoStep calls of h = 1 ms (the communication point is n*h, never
 * accumulated), reads every listed output with fmi2GetReal after
 * initialisation and after every step, and writes a CSV (time, outputs)
 * with %.17g, which round-trips every double exactly. Any status other than
 * fmi2OK is reported and makes the exit code non-zero.
 *
 * Usage: driver <library.so|library.dll> <guid> <outputs.txt> <out.csv>
 * outputs.txt: one output per line, "<valueReference> <name>" (the test
 * writes it from the causality="output" variables of modelDescription.xml). */

#include <stdarg.h>

#include "driver_common.h"
#include "../fmi2_abi.h"

typedef fmi2Component (*fmi2InstantiateTYPE)(const char *, int, const char *, const char *,
                                             const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef fmi2Status (*fmi2SetupExperimentTYPE)(fmi2Component, fmi2Boolean, double, double, fmi2Boolean, double);
typedef fmi2Status (*fmi2ComponentTYPE)(fmi2Component);
typedef fmi2Status (*fmi2DoStepTYPE)(fmi2Component, double, double, fmi2Boolean);
typedef fmi2Status (*fmi2GetRealTYPE)(fmi2Component, const fmi2ValueReference *, size_t, double *);
typedef void (*fmi2FreeInstanceTYPE)(fmi2Component);

static unsigned long messages = 0;

/* Formats like a real importer would (the FMU passes "%s" as the format). */
static void logger(void *env, const char *name, fmi2Status status, const char *category, const char *format, ...) {
    char buffer[2048];
    va_list args;
    va_start(args, format);
    vsnprintf(buffer, sizeof buffer, format, args);
    va_end(args);
    (void)env;
    messages++;
    if (status != 0) fprintf(stderr, "[%s] %s (status %d): %s\n", category ? category : "", name ? name : "", status, buffer);
}

#define LOAD(name)                                                            \
    name##TYPE name = (name##TYPE)symbol(lib, #name);                         \
    if (!name) { fprintf(stderr, "missing export %s\n", #name); return 2; }

int main(int argc, char **argv) {
    if (argc != 5) {
        fprintf(stderr, "usage: %s <library.so|library.dll> <guid> <outputs.txt> <out.csv>\n", argv[0]);
        return 2;
    }
    static fmi2ValueReference vrs[MAX_OUTPUTS];
    static char names[MAX_OUTPUTS][128];
    size_t n_outputs = read_outputs(argv[3], vrs, names);
    if (n_outputs == 0) return 2;

    library lib = open_library(argv[1]);
    if (!lib) { report_open_error(argv[1]); return 2; }
    LOAD(fmi2Instantiate)
    LOAD(fmi2SetupExperiment)
    LOAD_AS(fmi2ComponentTYPE, fmi2EnterInitializationMode)
    LOAD_AS(fmi2ComponentTYPE, fmi2ExitInitializationMode)
    LOAD_AS(fmi2ComponentTYPE, fmi2Terminate)
    LOAD(fmi2DoStep)
    LOAD(fmi2GetReal)
    LOAD(fmi2FreeInstance)

    FILE *out = fopen(argv[4], "w");
    if (!out) { perror(argv[4]); return 2; }
    fprintf(out, "time");
    for (size_t i = 0; i < n_outputs; i++) fprintf(out, ",%s", names[i]);
    fprintf(out, "\n");

    fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
    fmi2Component c = fmi2Instantiate("crosscheck", 1 /* fmi2CoSimulation */, argv[2], NULL, &callbacks, 0, 0);
    if (!c) { fprintf(stderr, "fmi2Instantiate failed\n"); return 1; }
    check(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, STEPS * STEP_SIZE), "fmi2SetupExperiment", -1);
    check(fmi2EnterInitializationMode(c), "fmi2EnterInitializationMode", -1);
    check(fmi2ExitInitializationMode(c), "fmi2ExitInitializationMode", -1);

    double values[MAX_OUTPUTS];
    for (long n = 0; n <= STEPS && failures == 0; n++) {
        if (n > 0 && check(fmi2DoStep(c, (n - 1) * STEP_SIZE, STEP_SIZE, 1), "fmi2DoStep", n) != 0) break;
        if (check(fmi2GetReal(c, vrs, n_outputs, values), "fmi2GetReal", n) != 0) break;
        fprintf(out, "%.17g", n * STEP_SIZE);
        for (size_t i = 0; i < n_outputs; i++) fprintf(out, ",%.17g", values[i]);
        fprintf(out, "\n");
    }
    if (failures == 0) check(fmi2Terminate(c), "fmi2Terminate", -1);
    fmi2FreeInstance(c);
    close_library(lib);
    if (fclose(out) != 0) { perror(argv[4]); return 2; }
    printf("%d steps, %zu outputs, %lu log messages, %d non-OK statuses\n", STEPS, n_outputs, messages, failures);
    return failures != 0;
}
