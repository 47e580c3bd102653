/* What driver.c (FMI 2.0) and driver_fmi3.c (FMI 3.0) share: loading the
 * library on Windows (LoadLibrary / GetProcAddress, mingw-w64) and POSIX
 * (dlopen), resolving an export, counting non-OK statuses, and reading the
 * list of outputs ("<valueReference> <name>" per line). Both standards'
 * statuses are ints with OK = 0. */
#ifndef DRIVER_COMMON_H
#define DRIVER_COMMON_H

#ifdef _WIN32
/* C99 printf from mingw-w64 (linked statically), not msvcrt's. */
#define __USE_MINGW_ANSI_STDIO 1
#include <windows.h>
#else
#include <dlfcn.h>
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define STEPS 2000
#define STEP_SIZE 1e-3
#define MAX_OUTPUTS 256

typedef void (*generic_fn)(void);

#ifdef _WIN32
typedef HMODULE library;
static library open_library(const char *path) {
    /* The DLL's own directory is searched for its dependencies, as FMU importers do. */
    return LoadLibraryExA(path, NULL, LOAD_WITH_ALTERED_SEARCH_PATH);
}
static generic_fn symbol(library lib, const char *name) { return (generic_fn)(void *)GetProcAddress(lib, name); }
static void report_open_error(const char *path) { fprintf(stderr, "LoadLibrary(%s) failed: error %lu\n", path, (unsigned long)GetLastError()); }
static void close_library(library lib) { FreeLibrary(lib); }
#else
typedef void *library;
static library open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static generic_fn symbol(library lib, const char *name) {
    generic_fn f;
    void *p = dlsym(lib, name);
    memcpy(&f, &p, sizeof f); /* POSIX: object and function pointers share a representation */
    return f;
}
static void report_open_error(const char *path) { fprintf(stderr, "dlopen(%s) failed: %s\n", path, dlerror()); }
static void close_library(library lib) { dlclose(lib); }
#endif

#define LOAD_AS(type, name)                                                   \
    type name = (type)symbol(lib, #name);                                     \
    if (!name) { fprintf(stderr, "missing export %s\n", #name); return 2; }

static int failures = 0;
static int check(int status, const char *what, long step) {
    if (status != 0) {
        fprintf(stderr, "%s returned status %d (step %ld)\n", what, status, step);
        failures++;
    }
    return status;
}

/* Reads up to MAX_OUTPUTS "<valueReference> <name>" lines; returns how many, 0 on failure (reported). */
static size_t read_outputs(const char *path, unsigned int vrs[MAX_OUTPUTS], char names[MAX_OUTPUTS][128]) {
    size_t n = 0;
    FILE *list = fopen(path, "r");
    if (!list) { perror(path); return 0; }
    unsigned int vr;
    while (n < MAX_OUTPUTS && fscanf(list, "%u %127s", &vr, names[n]) == 2) vrs[n++] = vr;
    fclose(list);
    if (n == 0) fprintf(stderr, "no outputs in %s\n", path);
    return n;
}

#endif
