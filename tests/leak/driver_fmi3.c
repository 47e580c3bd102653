/* Leak check driver for FMI 3.0: loads the FMU's shared library with dlopen
 * and runs N Co-Simulation cycles of fmi3InstantiateCoSimulation, initialise,
 * 100 steps (fmi3DoStep with its four outputs, every output read, the array
 * modes.frequency and time read), FMU state get/serialise/deserialise/set/
 * free, a directional and an adjoint derivative, and free; then N Model
 * Exchange cycles of fmi3InstantiateModelExchange, initialise, event mode
 * (fmi3UpdateDiscreteStates), continuous-time mode, 100 right-hand sides of
 * an explicit Euler host (set time, set states, get derivatives, get outputs,
 * completed integrator step), the one time event on the way, an FMU state
 * round trip, and free. One cycle in ten ends in an error instead of
 * fmi3Terminate. Run under valgrind by tests/leak/leak_check.sh, once per model.
 * Usage: driver_fmi3 <library.so> <instantiation token> <cycles> <number of continuous states>
 *                    <output value references, comma-separated> <modes.frequency's vr, or - if none>
 *                    <an output's vr> <an input's vr> <states: "stepped" or "start">
 * (the derivatives are of that output with respect to that input). "start" takes the FMU state round
 * trips right after initialisation (Co-Simulation) and entering continuous-time mode (Model
 * Exchange), instead of after the steps. */
#include <dlfcn.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The few types of fmi3PlatformTypes.h / fmi3FunctionTypes.h this driver needs. */
typedef void *fmi3Instance;
typedef void *fmi3FMUState;
typedef unsigned int fmi3ValueReference;
typedef int fmi3Status; /* fmi3OK = 0, fmi3Error = 3 */
typedef void (*fmi3LogMessageCallback)(void *env, fmi3Status status, const char *category, const char *message);

static unsigned long messages = 0;

#define MAX_OUTPUTS 256

/* Parses "28,29,30" into vrs; returns the count, or -1 if malformed or too many. */
static int parse_vrs(const char *text, fmi3ValueReference *vrs) {
    int n = 0;
    for (const char *p = text; *p;) {
        char *end;
        unsigned long v = strtoul(p, &end, 10);
        if (end == p || n == MAX_OUTPUTS) return -1;
        vrs[n++] = (fmi3ValueReference)v;
        p = *end == ',' ? end + 1 : end;
        if (*end && *end != ',') return -1;
    }
    return n;
}

static void logger(void *env, fmi3Status status, const char *category, const char *message) {
    (void)env; (void)status; (void)category; (void)message;
    messages++;
}

#define LOAD(type, name)                                          \
    __typeof__(type) name = (__typeof__(type))dlsym(lib, #name);  \
    if (!name) { fprintf(stderr, "missing %s\n", #name); return 2; }

int main(int argc, char **argv) {
    if (argc != 11 || (strcmp(argv[9], "stepped") != 0 && strcmp(argv[9], "start") != 0)) {
        fprintf(stderr, "usage: %s <library.so> <token> <cycles> <nx> <output vrs> <array vr> <output vr> <input vr> "
                "<stepped|start> <time events per cycle: 1, or 0 without a road>\n", argv[0]);
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    LOAD(fmi3Instance (*)(const char *, const char *, const char *, bool, bool, bool, bool, const fmi3ValueReference *,
                          size_t, void *, fmi3LogMessageCallback, void *), fmi3InstantiateCoSimulation)
    LOAD(fmi3Instance (*)(const char *, const char *, const char *, bool, bool, void *, fmi3LogMessageCallback),
         fmi3InstantiateModelExchange)
    LOAD(fmi3Status (*)(fmi3Instance, bool, double, double, bool, double), fmi3EnterInitializationMode)
    LOAD(fmi3Status (*)(fmi3Instance), fmi3ExitInitializationMode)
    LOAD(fmi3Status (*)(fmi3Instance, double, double, bool, bool *, bool *, bool *, double *), fmi3DoStep)
    LOAD(fmi3Status (*)(fmi3Instance, const fmi3ValueReference *, size_t, double *, size_t), fmi3GetFloat64)
    LOAD(fmi3Status (*)(fmi3Instance, const fmi3ValueReference *, size_t, const double *, size_t), fmi3SetFloat64)
    LOAD(fmi3Status (*)(fmi3Instance, fmi3FMUState *), fmi3GetFMUState)
    LOAD(fmi3Status (*)(fmi3Instance, fmi3FMUState), fmi3SetFMUState)
    LOAD(fmi3Status (*)(fmi3Instance, fmi3FMUState *), fmi3FreeFMUState)
    LOAD(fmi3Status (*)(fmi3Instance, fmi3FMUState, size_t *), fmi3SerializedFMUStateSize)
    LOAD(fmi3Status (*)(fmi3Instance, fmi3FMUState, unsigned char *, size_t), fmi3SerializeFMUState)
    LOAD(fmi3Status (*)(fmi3Instance, const unsigned char *, size_t, fmi3FMUState *), fmi3DeserializeFMUState)
    LOAD(fmi3Status (*)(fmi3Instance, const fmi3ValueReference *, size_t, const fmi3ValueReference *, size_t,
                        const double *, size_t, double *, size_t), fmi3GetDirectionalDerivative)
    LOAD(fmi3Status (*)(fmi3Instance, const fmi3ValueReference *, size_t, const fmi3ValueReference *, size_t,
                        const double *, size_t, double *, size_t), fmi3GetAdjointDerivative)
    LOAD(fmi3Status (*)(fmi3Instance), fmi3Terminate)
    LOAD(void (*)(fmi3Instance), fmi3FreeInstance)
    LOAD(fmi3Status (*)(fmi3Instance, bool *, bool *, bool *, bool *, bool *, double *), fmi3UpdateDiscreteStates)
    LOAD(fmi3Status (*)(fmi3Instance), fmi3EnterEventMode)
    LOAD(fmi3Status (*)(fmi3Instance), fmi3EnterContinuousTimeMode)
    LOAD(fmi3Status (*)(fmi3Instance, bool, bool *, bool *), fmi3CompletedIntegratorStep)
    LOAD(fmi3Status (*)(fmi3Instance, double), fmi3SetTime)
    LOAD(fmi3Status (*)(fmi3Instance, const double *, size_t), fmi3SetContinuousStates)
    LOAD(fmi3Status (*)(fmi3Instance, double *, size_t), fmi3GetContinuousStateDerivatives)
    LOAD(fmi3Status (*)(fmi3Instance, double *, size_t), fmi3GetContinuousStates)

    const int cycles = atoi(argv[3]);
    const char *token = argv[2];
    fmi3ValueReference outputs[MAX_OUTPUTS];
    const int n_outputs = parse_vrs(argv[5], outputs);
    if (n_outputs <= 0) { fprintf(stderr, "bad output list %s\n", argv[5]); return 2; }
    const size_t n_values = (size_t)n_outputs;
    /* The array (modes.frequency: 6 values) and time, or time alone. */
    const int has_array = strcmp(argv[6], "-") != 0;
    const fmi3ValueReference arrays[2] = {has_array ? (fmi3ValueReference)atol(argv[6]) : 0, 1000000};
    /* An acceleration output and an input (the road, or the part's coupling input). */
    const fmi3ValueReference unknown = (fmi3ValueReference)atol(argv[7]), known = (fmi3ValueReference)atol(argv[8]);
    const int state_at_start = strcmp(argv[9], "start") == 0;
    /* The rear tyres' entry onto the road, once per cycle (MRBDPack4 has no road: none). */
    const int events_per_cycle = atoi(argv[10]);
    const fmi3ValueReference current = 1;
    double values[MAX_OUTPUTS], modes[7], seed = 1.0, sensitivity = 0.0, bad_current = 3.0;
    int failures = 0;

    /* One FMU-state round trip: get, serialise, deserialise, set, free both. */
#define ROUND_TRIP(c, failures)                                                       \
    do {                                                                              \
        fmi3FMUState state = NULL, copy = NULL;                                       \
        size_t size = 0;                                                              \
        failures += fmi3GetFMUState(c, &state) != 0;                                  \
        failures += fmi3SerializedFMUStateSize(c, state, &size) != 0;                 \
        unsigned char *bytes = malloc(size);                                          \
        failures += fmi3SerializeFMUState(c, state, bytes, size) != 0;                \
        failures += fmi3DeserializeFMUState(c, bytes, size, &copy) != 0;              \
        failures += fmi3SetFMUState(c, copy) != 0;                                    \
        free(bytes);                                                                  \
        failures += fmi3FreeFMUState(c, &state) != 0;                                 \
        failures += fmi3FreeFMUState(c, &copy) != 0;                                  \
    } while (0)

    for (int cycle = 0; cycle < cycles; cycle++) {
        fmi3Instance c = fmi3InstantiateCoSimulation("leak3", token, NULL, false, cycle % 2, false, false, NULL, 0,
                                                     NULL, logger, NULL);
        if (!c) { fprintf(stderr, "fmi3InstantiateCoSimulation failed\n"); return 1; }
        failures += fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0) != 0;
        failures += fmi3ExitInitializationMode(c) != 0;
        if (state_at_start) ROUND_TRIP(c, failures);
        double t = 0.0;
        for (int n = 0; n < 100; n++) {
            bool event = true, terminate = true, early = true;
            failures += fmi3DoStep(c, t, 1e-3, true, &event, &terminate, &early, &t) != 0 || event || terminate || early;
            failures += fmi3GetFloat64(c, outputs, n_values, values, n_values) != 0;
        }
        failures += (has_array ? fmi3GetFloat64(c, arrays, 2, modes, 7) : fmi3GetFloat64(c, arrays + 1, 1, modes, 1)) != 0;
        failures += fmi3GetDirectionalDerivative(c, &unknown, 1, &known, 1, &seed, 1, &sensitivity, 1) != 0;
        failures += fmi3GetAdjointDerivative(c, &unknown, 1, &known, 1, &seed, 1, &sensitivity, 1) != 0;
        if (!state_at_start) ROUND_TRIP(c, failures);
        /* An error path too: it logs and moves the instance to the error state. */
        if (cycle % 10 == 0) failures += fmi3SetFloat64(c, &current, 1, &bad_current, 1) != 3;
        else failures += fmi3Terminate(c) != 0;
        fmi3FreeInstance(c);
    }
    printf("%d FMI 3.0 Co-Simulation cycles, %lu log messages, %d unexpected statuses\n", cycles, messages, failures);

    const size_t nx = (size_t)atol(argv[4]);
    double *x = malloc(nx * sizeof *x), *dx = malloc(nx * sizeof *dx);
    const double h = 5e-3; /* 100 right-hand sides over 0.5 s: past the rear tyre's entry */
    int me_failures = 0, events = 0;
    unsigned long me_messages = messages;
    for (int cycle = 0; cycle < cycles; cycle++) {
        fmi3Instance c = fmi3InstantiateModelExchange("leak3-me", token, NULL, false, cycle % 2, NULL, logger);
        if (!c) { fprintf(stderr, "fmi3InstantiateModelExchange failed\n"); return 1; }
        bool update, terminate, nominals, changed, defined;
        double next = 0.0;
        me_failures += fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0) != 0;
        me_failures += fmi3ExitInitializationMode(c) != 0;
        me_failures += fmi3UpdateDiscreteStates(c, &update, &terminate, &nominals, &changed, &defined, &next) != 0 ||
                       defined != (events_per_cycle > 0);
        me_failures += fmi3EnterContinuousTimeMode(c) != 0;
        me_failures += fmi3GetContinuousStates(c, x, nx) != 0;
        if (state_at_start) ROUND_TRIP(c, me_failures);
        double t = 0.0;
        for (int n = 0; n < 100; n++) {
            bool enter = true, stop = true;
            me_failures += fmi3SetTime(c, t) != 0;
            me_failures += fmi3SetContinuousStates(c, x, nx) != 0;
            me_failures += fmi3GetContinuousStateDerivatives(c, dx, nx) != 0;
            me_failures += fmi3GetFloat64(c, outputs, n_values, values, n_values) != 0;
            me_failures += fmi3CompletedIntegratorStep(c, true, &enter, &stop) != 0 || enter || stop;
            const int event_now = defined && t + h >= next;
            const double step = event_now ? next - t : h;
            for (size_t k = 0; k < nx; k++) x[k] += step * dx[k];
            t += step;
            if (event_now) { /* integrate exactly to the time event, then the event iteration there */
                me_failures += fmi3SetTime(c, t) != 0;
                me_failures += fmi3SetContinuousStates(c, x, nx) != 0;
                me_failures += fmi3EnterEventMode(c) != 0;
                me_failures += fmi3UpdateDiscreteStates(c, &update, &terminate, &nominals, &changed, &defined, &next) != 0 || defined;
                me_failures += fmi3EnterContinuousTimeMode(c) != 0;
                events++;
            }
        }
        if (!state_at_start) ROUND_TRIP(c, me_failures);
        /* An error path too: a state vector of the wrong length. */
        if (cycle % 10 == 0) me_failures += fmi3SetContinuousStates(c, x, nx - 1) != 3;
        else me_failures += fmi3Terminate(c) != 0;
        fmi3FreeInstance(c);
    }
    free(x);
    free(dx);
    dlclose(lib);
    printf("%d FMI 3.0 Model Exchange cycles, %d time events, %lu log messages, %d unexpected statuses\n", cycles, events,
           messages - me_messages, me_failures);
    return failures + me_failures != 0 || events != cycles * events_per_cycle;
}
