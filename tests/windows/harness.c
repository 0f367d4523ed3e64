/* A minimal FMI 2.0 Co-Simulation importer in C, built for Linux (dlopen) and for Windows
 * (LoadLibrary, run under wine) from the same source, so tests can check that the win64
 * binary of an FMU computes exactly what the linux64 one does.
 *
 * usage: harness LIBRARY GUID STEPS STEP_SIZE [SET_VR SET_VALUE]... -- READ_VR...
 * Prints one line per read value reference: "vr value" with 17 significant digits. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdarg.h>
#ifdef _WIN32
#include <windows.h>
#define LOAD(path) (void *)LoadLibraryA(path)
#define SYMBOL(lib, name) (void *)GetProcAddress((HMODULE)(lib), name)
#else
#include <dlfcn.h>
#define LOAD(path) dlopen(path, RTLD_NOW | RTLD_LOCAL)
#define SYMBOL(lib, name) dlsym(lib, name)
#endif

typedef void *component;
typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocate)(size_t, size_t);
    void (*free)(void *);
    void (*step_finished)(void *, int);
    void *environment;
} callbacks;

static void logger(void *env, const char *name, int status, const char *category, const char *format, ...) {
    va_list args;
    (void)env;
    va_start(args, format);
    fprintf(stderr, "[%s %d %s] ", name, status, category);
    vfprintf(stderr, format, args);
    fprintf(stderr, "\n");
    va_end(args);
}

#define REQUIRE(expr) do { int s_ = (expr); if (s_ != 0) { fprintf(stderr, "%s returned %d\n", #expr, s_); return 2; } } while (0)

int main(int argc, char **argv) {
    if (argc < 6) { fprintf(stderr, "usage: harness LIB GUID STEPS STEP [VR VALUE]... -- VR...\n"); return 1; }
    void *lib = LOAD(argv[1]);
    if (!lib) { fprintf(stderr, "cannot load %s\n", argv[1]); return 1; }
    component (*instantiate)(const char *, int, const char *, const char *, const callbacks *, int, int) = SYMBOL(lib, "fmi2Instantiate");
    int (*setup)(component, int, double, double, int, double) = SYMBOL(lib, "fmi2SetupExperiment");
    int (*enter)(component) = SYMBOL(lib, "fmi2EnterInitializationMode");
    int (*exit_init)(component) = SYMBOL(lib, "fmi2ExitInitializationMode");
    int (*set_real)(component, const unsigned *, size_t, const double *) = SYMBOL(lib, "fmi2SetReal");
    int (*get_real)(component, const unsigned *, size_t, double *) = SYMBOL(lib, "fmi2GetReal");
    int (*do_step)(component, double, double, int) = SYMBOL(lib, "fmi2DoStep");
    void (*free_instance)(component) = SYMBOL(lib, "fmi2FreeInstance");
    if (!instantiate || !setup || !enter || !exit_init || !set_real || !get_real || !do_step || !free_instance) {
        fprintf(stderr, "missing FMI symbols\n"); return 1;
    }
    callbacks cb = { logger, NULL, NULL, NULL, NULL };
    component c = instantiate("harness", 1, argv[2], "", &cb, 0, 0);
    if (!c) { fprintf(stderr, "fmi2Instantiate failed\n"); return 2; }
    int steps = atoi(argv[3]);
    double h = atof(argv[4]);
    int i = 5;
    REQUIRE(setup(c, 0, 0.0, 0.0, 0, 0.0));
    REQUIRE(enter(c));
    for (; i + 1 < argc && strcmp(argv[i], "--") != 0; i += 2) {
        unsigned vr = (unsigned)atoi(argv[i]);
        double value = atof(argv[i + 1]);
        REQUIRE(set_real(c, &vr, 1, &value));
    }
    REQUIRE(exit_init(c));
    for (int k = 0; k < steps; k++) REQUIRE(do_step(c, k * h, h, 1));
    for (i = i + 1; i < argc; i++) {
        unsigned vr = (unsigned)atoi(argv[i]);
        double value;
        REQUIRE(get_real(c, &vr, 1, &value));
        printf("%u %.17g\n", vr, value);
    }
    free_instance(c);
    return 0;
}
