/* Cross-platform FMI 3.0 Co-Simulation driver for the win64 check
 * (tests/win64/run_wine_test.sh --fmi3): the FMI 3.0 twin of driver.c. The
 * same source builds natively (gcc, dlopen) and for Windows
 * (x86_64-w64-mingw32-gcc -static, LoadLibrary / GetProcAddress).
 *
 * It instantiates the FMU with fmi3InstantiateCoSimulation, initialises it
 * (stop time 2 s), takes 2000 fmi3DoStep calls of h = 1 ms (the communication
 * point is n*h, never accumulated), checks fmi3DoStep's outputs (no event, no
 * termination, no early return, lastSuccessfulTime = the step's end), reads
 * every listed output with fmi3GetFloat64 after initialisation and after every
 * step, and writes a CSV (time, outputs) with %.17g, which round-trips every
 * double exactly. Any status other than fmi3OK is reported and makes the exit
 * code non-zero.
 *
 * Usage: driver_fmi3 <library.so|library.dll> <instantiation token> <outputs.txt> <out.csv>
 * outputs.txt: one output per line, "<valueReference> <name>". */

#include <stdbool.h>
#include <stddef.h>

#include "driver_common.h"

typedef void *fmi3Instance;
typedef unsigned int fmi3ValueReference;
typedef int fmi3Status;
typedef void (*fmi3LogMessageCallback)(void *, fmi3Status, const char *, const char *);
typedef fmi3Instance (*fmi3InstantiateCoSimulationTYPE)(const char *, const char *, const char *, bool, bool, bool, bool,
                                                        const fmi3ValueReference *, size_t, void *,
                                                        fmi3LogMessageCallback, void *);
typedef fmi3Status (*fmi3EnterInitializationModeTYPE)(fmi3Instance, bool, double, double, bool, double);
typedef fmi3Status (*fmi3InstanceTYPE)(fmi3Instance);
typedef fmi3Status (*fmi3DoStepTYPE)(fmi3Instance, double, double, bool, bool *, bool *, bool *, double *);
typedef fmi3Status (*fmi3GetFloat64TYPE)(fmi3Instance, const fmi3ValueReference *, size_t, double *, size_t);
typedef void (*fmi3FreeInstanceTYPE)(fmi3Instance);

static unsigned long messages = 0;

static void logger(void *env, fmi3Status status, const char *category, const char *message) {
    (void)env;
    messages++;
    if (status != 0) fprintf(stderr, "[%s] (status %d): %s\n", category ? category : "", status, message ? message : "");
}

int main(int argc, char **argv) {
    if (argc != 5) {
        fprintf(stderr, "usage: %s <library.so|library.dll> <token> <outputs.txt> <out.csv>\n", argv[0]);
        return 2;
    }
    static fmi3ValueReference vrs[MAX_OUTPUTS];
    static char names[MAX_OUTPUTS][128];
    size_t n_outputs = read_outputs(argv[3], vrs, names);
    if (n_outputs == 0) return 2;

    library lib = open_library(argv[1]);
    if (!lib) { report_open_error(argv[1]); return 2; }
    LOAD_AS(fmi3InstantiateCoSimulationTYPE, fmi3InstantiateCoSimulation)
    LOAD_AS(fmi3EnterInitializationModeTYPE, fmi3EnterInitializationMode)
    LOAD_AS(fmi3InstanceTYPE, fmi3ExitInitializationMode)
    LOAD_AS(fmi3InstanceTYPE, fmi3Terminate)
    LOAD_AS(fmi3DoStepTYPE, fmi3DoStep)
    LOAD_AS(fmi3GetFloat64TYPE, fmi3GetFloat64)
    LOAD_AS(fmi3FreeInstanceTYPE, fmi3FreeInstance)

    FILE *out = fopen(argv[4], "w");
    if (!out) { perror(argv[4]); return 2; }
    fprintf(out, "time");
    for (size_t i = 0; i < n_outputs; i++) fprintf(out, ",%s", names[i]);
    fprintf(out, "\n");

    fmi3Instance c = fmi3InstantiateCoSimulation("crosscheck3", argv[2], NULL, false, false, false, false, NULL, 0,
                                                 NULL, logger, NULL);
    if (!c) { fprintf(stderr, "fmi3InstantiateCoSimulation failed\n"); return 1; }
    check(fmi3EnterInitializationMode(c, false, 0.0, 0.0, true, STEPS * STEP_SIZE), "fmi3EnterInitializationMode", -1);
    check(fmi3ExitInitializationMode(c), "fmi3ExitInitializationMode", -1);

    double values[MAX_OUTPUTS];
    for (long n = 0; n <= STEPS && failures == 0; n++) {
        if (n > 0) {
            bool event = true, terminate = true, early = true;
            double last = -1.0;
            if (check(fmi3DoStep(c, (n - 1) * STEP_SIZE, STEP_SIZE, true, &event, &terminate, &early, &last), "fmi3DoStep", n) != 0) break;
            if (event || terminate || early || last != (n - 1) * STEP_SIZE + STEP_SIZE) {
                fprintf(stderr, "fmi3DoStep outputs at step %ld: event %d, terminate %d, early %d, lastSuccessfulTime %.17g\n",
                        n, event, terminate, early, last);
                failures++;
                break;
            }
        }
        if (check(fmi3GetFloat64(c, vrs, n_outputs, values, n_outputs), "fmi3GetFloat64", n) != 0) break;
        fprintf(out, "%.17g", n * STEP_SIZE);
        for (size_t i = 0; i < n_outputs; i++) fprintf(out, ",%.17g", values[i]);
        fprintf(out, "\n");
    }
    if (failures == 0) check(fmi3Terminate(c), "fmi3Terminate", -1);
    fmi3FreeInstance(c);
    close_library(lib);
    if (fclose(out) != 0) { perror(argv[4]); return 2; }
    printf("%d steps, %zu outputs, %lu log messages, %d non-OK statuses\n", STEPS, n_outputs, messages, failures);
    return failures != 0;
}
