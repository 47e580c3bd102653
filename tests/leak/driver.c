/* Leak check driver: loads the FMU's shared library with dlopen and runs
 * N Co-Simulation cycles of instantiate, initialise, 100 steps (with outputs
 * read), FMU state get/serialise/deserialise/free, and free; then N Model
 * Exchange cycles of instantiate, initialise, event mode, continuous-time
 * mode, 100 right-hand sides of an explicit Euler host (set time, set states,
 * get derivatives, get outputs), the one time event on the way, and free.
 * Run under valgrind by tests/leak/leak_check.sh, once per model.
 * Usage: driver <library.so> <guid> <cycles> <number of continuous states>
 *               <output value references, comma-separated> <states: "stepped" or "start">
 * "start" takes the Co-Simulation FMU state right after initialisation (and restores it after the
 * steps) instead of after the steps. */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../fmi2_abi.h"

#define MAX_OUTPUTS 256

/* Parses "28,29,30" into vrs; returns the count, or -1 if malformed or too many. */
static int parse_vrs(const char *text, fmi2ValueReference *vrs) {
    int n = 0;
    for (const char *p = text; *p;) {
        char *end;
        unsigned long v = strtoul(p, &end, 10);
        if (end == p || n == MAX_OUTPUTS) return -1;
        vrs[n++] = (fmi2ValueReference)v;
        p = *end == ',' ? end + 1 : end;
        if (*end && *end != ',') return -1;
    }
    return n;
}

static unsigned long messages = 0;

/* Formats like a real importer would, so the "%s" contract is exercised. */
static void logger(void *env, const char *name, fmi2Status status, const char *category, const char *format, ...) {
    char buffer[1024];
    va_list args;
    va_start(args, format);
    vsnprintf(buffer, sizeof buffer, format, args);
    va_end(args);
    (void)env; (void)name; (void)status; (void)category;
    messages++;
}

#define LOAD(type, name)                                          \
    __typeof__(type) name = (__typeof__(type))dlsym(lib, #name);  \
    if (!name) { fprintf(stderr, "missing %s\n", #name); return 2; }

int main(int argc, char **argv) {
    if (argc != 8 || (strcmp(argv[6], "stepped") != 0 && strcmp(argv[6], "start") != 0)) {
        fprintf(stderr, "usage: %s <library.so> <guid> <cycles> <nx> <output vrs> <stepped|start> "
                "<time events per cycle: 1, or 0 without a road>\n", argv[0]);
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    LOAD(fmi2Component (*)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, int, int), fmi2Instantiate)
    LOAD(fmi2Status (*)(fmi2Component, int, double, double, int, double), fmi2SetupExperiment)
    LOAD(fmi2Status (*)(fmi2Component), fmi2EnterInitializationMode)
    LOAD(fmi2Status (*)(fmi2Component), fmi2ExitInitializationMode)
    LOAD(fmi2Status (*)(fmi2Component, double, double, int), fmi2DoStep)
    LOAD(fmi2Status (*)(fmi2Component, const fmi2ValueReference *, size_t, double *), fmi2GetReal)
    LOAD(fmi2Status (*)(fmi2Component, const fmi2ValueReference *, size_t, const double *), fmi2SetReal)
    LOAD(fmi2Status (*)(fmi2Component, fmi2FMUstate *), fmi2GetFMUstate)
    LOAD(fmi2Status (*)(fmi2Component, fmi2FMUstate), fmi2SetFMUstate)
    LOAD(fmi2Status (*)(fmi2Component, fmi2FMUstate *), fmi2FreeFMUstate)
    LOAD(fmi2Status (*)(fmi2Component, fmi2FMUstate, size_t *), fmi2SerializedFMUstateSize)
    LOAD(fmi2Status (*)(fmi2Component, fmi2FMUstate, char *, size_t), fmi2SerializeFMUstate)
    LOAD(fmi2Status (*)(fmi2Component, const char *, size_t, fmi2FMUstate *), fmi2DeSerializeFMUstate)
    LOAD(fmi2Status (*)(fmi2Component), fmi2Terminate)
    LOAD(void (*)(fmi2Component), fmi2FreeInstance)
    LOAD(fmi2Status (*)(fmi2Component, fmi2EventInfo *), fmi2NewDiscreteStates)
    LOAD(fmi2Status (*)(fmi2Component), fmi2EnterEventMode)
    LOAD(fmi2Status (*)(fmi2Component), fmi2EnterContinuousTimeMode)
    LOAD(fmi2Status (*)(fmi2Component, fmi2Boolean, fmi2Boolean *, fmi2Boolean *), fmi2CompletedIntegratorStep)
    LOAD(fmi2Status (*)(fmi2Component, double), fmi2SetTime)
    LOAD(fmi2Status (*)(fmi2Component, const double *, size_t), fmi2SetContinuousStates)
    LOAD(fmi2Status (*)(fmi2Component, double *, size_t), fmi2GetDerivatives)
    LOAD(fmi2Status (*)(fmi2Component, double *, size_t), fmi2GetContinuousStates)

    const int cycles = atoi(argv[3]);
    fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
    fmi2ValueReference outputs[MAX_OUTPUTS];
    const int n_outputs = parse_vrs(argv[5], outputs);
    if (n_outputs <= 0) { fprintf(stderr, "bad output list %s\n", argv[5]); return 2; }
    const int state_at_start = strcmp(argv[6], "start") == 0;
    /* The rear tyres' entry onto the road, once per cycle (MRBDPack4 has no road: none). */
    const int events_per_cycle = atoi(argv[7]);
    double values[MAX_OUTPUTS], bad_current = 3.0;
    fmi2ValueReference current = 1;
    int failures = 0;
    for (int cycle = 0; cycle < cycles; cycle++) {
        fmi2Component c = fmi2Instantiate("leak", 1, argv[2], NULL, &callbacks, 0, cycle % 2);
        if (!c) { fprintf(stderr, "instantiate failed\n"); return 1; }
        failures += fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) != 0;
        failures += fmi2EnterInitializationMode(c) != 0;
        failures += fmi2ExitInitializationMode(c) != 0;
        fmi2FMUstate state = NULL, copy = NULL;
        if (state_at_start) failures += fmi2GetFMUstate(c, &state) != 0;
        for (int n = 0; n < 100; n++) {
            failures += fmi2DoStep(c, n * 1e-3, 1e-3, 1) != 0;
            failures += fmi2GetReal(c, outputs, n_outputs, values) != 0;
        }
        size_t size = 0;
        if (!state_at_start) failures += fmi2GetFMUstate(c, &state) != 0;
        failures += fmi2SerializedFMUstateSize(c, state, &size) != 0;
        char *bytes = malloc(size);
        failures += fmi2SerializeFMUstate(c, state, bytes, size) != 0;
        failures += fmi2DeSerializeFMUstate(c, bytes, size, &copy) != 0;
        failures += fmi2SetFMUstate(c, copy) != 0;
        free(bytes);
        fmi2FreeFMUstate(c, &state);
        fmi2FreeFMUstate(c, &copy);
        /* An error path too: it logs and moves the instance to the error state. */
        if (cycle % 10 == 0) failures += fmi2SetReal(c, &current, 1, &bad_current) != 3;
        else failures += fmi2Terminate(c) != 0;
        fmi2FreeInstance(c);
    }
    printf("%d Co-Simulation cycles, %lu log messages, %d unexpected statuses\n", cycles, messages, failures);

    /* Model Exchange, as a host's solver drives it. */
    const size_t nx = (size_t)atol(argv[4]);
    double *x = malloc(nx * sizeof *x), *dx = malloc(nx * sizeof *dx);
    const double h = 5e-3; /* 100 right-hand sides over 0.5 s: past the rear tyre's entry */
    int me_failures = 0, events = 0;
    unsigned long me_messages = messages;
    for (int cycle = 0; cycle < cycles; cycle++) {
        fmi2Component c = fmi2Instantiate("leak-me", 0, argv[2], NULL, &callbacks, 0, cycle % 2);
        if (!c) { fprintf(stderr, "instantiate (Model Exchange) failed\n"); return 1; }
        fmi2EventInfo info;
        me_failures += fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) != 0;
        me_failures += fmi2EnterInitializationMode(c) != 0;
        me_failures += fmi2ExitInitializationMode(c) != 0;
        me_failures += fmi2NewDiscreteStates(c, &info) != 0 || info.nextEventTimeDefined != (events_per_cycle > 0);
        me_failures += fmi2EnterContinuousTimeMode(c) != 0;
        me_failures += fmi2GetContinuousStates(c, x, nx) != 0;
        double t = 0.0;
        for (int n = 0; n < 100; n++) {
            fmi2Boolean enter = 1, terminate = 1;
            me_failures += fmi2SetTime(c, t) != 0;
            me_failures += fmi2SetContinuousStates(c, x, nx) != 0;
            me_failures += fmi2GetDerivatives(c, dx, nx) != 0;
            me_failures += fmi2GetReal(c, outputs, n_outputs, values) != 0;
            me_failures += fmi2CompletedIntegratorStep(c, 1, &enter, &terminate) != 0 || enter || terminate;
            const int event_now = info.nextEventTimeDefined && t + h >= info.nextEventTime;
            const double step = event_now ? info.nextEventTime - t : h;
            for (size_t k = 0; k < nx; k++) x[k] += step * dx[k];
            t += step;
            if (event_now) { /* integrate exactly to the time event, then the event iteration there */
                me_failures += fmi2SetTime(c, t) != 0;
                me_failures += fmi2SetContinuousStates(c, x, nx) != 0;
                me_failures += fmi2EnterEventMode(c) != 0;
                me_failures += fmi2NewDiscreteStates(c, &info) != 0 || info.nextEventTimeDefined;
                me_failures += fmi2EnterContinuousTimeMode(c) != 0;
                events++;
            }
        }
        /* An error path too: a state vector of the wrong length. */
        if (cycle % 10 == 0) me_failures += fmi2SetContinuousStates(c, x, nx - 1) != 3;
        else me_failures += fmi2Terminate(c) != 0;
        fmi2FreeInstance(c);
    }
    free(x);
    free(dx);
    dlclose(lib);
    printf("%d Model Exchange cycles, %d time events, %lu log messages, %d unexpected statuses\n", cycles, events,
           messages - me_messages, me_failures);
    return failures + me_failures != 0 || events != cycles * events_per_cycle;
}
