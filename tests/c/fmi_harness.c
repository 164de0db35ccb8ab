/* A minimal FMI 2.0 Co-Simulation master for valgrind (tests/test_valgrind.py, issue 13).
 *
 *   fmi_harness SO GUID RESOURCE_URI STEPS STEP_SIZE
 *
 * dlopens the FMU binary SO and, on a second thread, runs: fmi2Instantiate, fmi2SetupExperiment,
 * fmi2Enter/ExitInitializationMode, STEPS x fmi2DoStep, fmi2GetFMUstate, fmi2SerializedFMUstateSize,
 * fmi2SerializeFMUstate, fmi2DeSerializeFMUstate, fmi2SetFMUstate, one more fmi2DoStep, fmi2FreeFMUstate
 * (both states), fmi2Terminate, fmi2FreeInstance. Then the main thread joins it, dlcloses SO and looks in
 * /proc/self/maps whether SO is still mapped. The calls run on their own thread so that thread-local
 * destructors the FMU registered have run before dlclose (while they are pending, glibc keeps the
 * object loaded, and its memory would be "still reachable" rather than lost).
 *
 * Exit status: 0 all calls OK and SO unloaded; 1 a call failed (or bad usage); 2 SO still mapped.
 * Build: cc -g -O1 -o fmi_harness fmi_harness.c -ldl -lpthread
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <limits.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef double fmi2Real;
typedef int fmi2Boolean;
typedef const char *fmi2String;
typedef char fmi2Byte;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;

typedef struct {
    void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef fmi2Component (*Instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String, const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef void (*FreeInstance)(fmi2Component);
typedef fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
typedef fmi2Status (*Simple)(fmi2Component);
typedef fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef fmi2Status (*GetFMUstate)(fmi2Component, fmi2FMUstate *);
typedef fmi2Status (*SetFMUstate)(fmi2Component, fmi2FMUstate);
typedef fmi2Status (*SerializedSize)(fmi2Component, fmi2FMUstate, size_t *);
typedef fmi2Status (*Serialize)(fmi2Component, fmi2FMUstate, fmi2Byte *, size_t);
typedef fmi2Status (*DeSerialize)(fmi2Component, const fmi2Byte *, size_t, fmi2FMUstate *);

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category, fmi2String message, ...) {
    va_list ap;
    (void)env;
    va_start(ap, message);
    fprintf(stderr, "fmi_harness: [%d|%s] %s: ", (int)status, category ? category : "", name ? name : "");
    vfprintf(stderr, message, ap);
    fputc('\n', stderr);
    va_end(ap);
}

struct job {
    void *lib;
    const char *guid, *resources;
    int steps;
    double h;
    int failed;
};

#define SYM(T, var, name)                                          \
    T var = (T)dlsym(j->lib, name);                                \
    if (!var) {                                                    \
        fprintf(stderr, "fmi_harness: %s is not exported\n", name); \
        j->failed = 1;                                             \
        return NULL;                                               \
    }

#define CHECK(call)                                                                   \
    do {                                                                              \
        fmi2Status s_ = (call);                                                       \
        if (s_ > fmi2Warning) {                                                       \
            fprintf(stderr, "fmi_harness: %s returned status %d\n", #call, (int)s_); \
            j->failed = 1;                                                            \
            goto out;                                                                 \
        }                                                                             \
    } while (0)

static void *run(void *arg) {
    struct job *j = arg;
    SYM(Instantiate, instantiate, "fmi2Instantiate")
    SYM(FreeInstance, free_instance, "fmi2FreeInstance")
    SYM(SetupExperiment, setup, "fmi2SetupExperiment")
    SYM(Simple, enter, "fmi2EnterInitializationMode")
    SYM(Simple, exit_init, "fmi2ExitInitializationMode")
    SYM(Simple, terminate, "fmi2Terminate")
    SYM(DoStep, do_step, "fmi2DoStep")
    SYM(GetFMUstate, get_state, "fmi2GetFMUstate")
    SYM(SetFMUstate, set_state, "fmi2SetFMUstate")
    SYM(GetFMUstate, free_state, "fmi2FreeFMUstate")
    SYM(SerializedSize, state_size, "fmi2SerializedFMUstateSize")
    SYM(Serialize, serialize, "fmi2SerializeFMUstate")
    SYM(DeSerialize, deserialize, "fmi2DeSerializeFMUstate")

    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2FMUstate s1 = NULL, s2 = NULL;
    fmi2Byte *bytes = NULL;
    size_t n = 0;
    double t = 0.0;
    fmi2Component c = instantiate("harness", fmi2CoSimulation, j->guid, j->resources, &cb, 0, 0);
    if (!c) {
        fprintf(stderr, "fmi_harness: fmi2Instantiate returned NULL\n");
        j->failed = 1;
        return NULL;
    }
    CHECK(setup(c, 0, 0.0, 0.0, 0, 0.0));
    CHECK(enter(c));
    CHECK(exit_init(c));
    for (int k = 0; k < j->steps; k++, t += j->h)
        CHECK(do_step(c, t, j->h, 1));
    CHECK(get_state(c, &s1));
    CHECK(state_size(c, s1, &n));
    bytes = malloc(n ? n : 1);
    CHECK(serialize(c, s1, bytes, n));
    CHECK(deserialize(c, bytes, n, &s2));
    CHECK(set_state(c, s2));
    CHECK(do_step(c, t, j->h, 1));
    CHECK(free_state(c, &s1));
    CHECK(free_state(c, &s2));
    CHECK(terminate(c));
out:
    if (s1)
        free_state(c, &s1);
    if (s2)
        free_state(c, &s2);
    free(bytes);
    free_instance(c);
    return NULL;
}

int main(int argc, char **argv) {
    if (argc != 6) {
        fprintf(stderr, "usage: %s SO GUID RESOURCE_URI STEPS STEP_SIZE\n", argv[0]);
        return 1;
    }
    char so[PATH_MAX];
    if (!realpath(argv[1], so)) {
        perror(argv[1]);
        return 1;
    }
    struct job j = {NULL, argv[2], argv[3], atoi(argv[4]), atof(argv[5]), 0};
    j.lib = dlopen(so, RTLD_NOW | RTLD_LOCAL);
    if (!j.lib) {
        fprintf(stderr, "fmi_harness: dlopen: %s\n", dlerror());
        return 1;
    }
    pthread_t th;
    if (pthread_create(&th, NULL, run, &j) != 0 || pthread_join(th, NULL) != 0) {
        fprintf(stderr, "fmi_harness: cannot run the calls on a thread\n");
        return 1;
    }
    if (dlclose(j.lib) != 0) {
        fprintf(stderr, "fmi_harness: dlclose: %s\n", dlerror());
        return 1;
    }
    int mapped = 0;
    FILE *maps = fopen("/proc/self/maps", "r");
    char line[PATH_MAX + 256];
    while (maps && fgets(line, sizeof line, maps))
        if (strstr(line, so))
            mapped = 1;
    if (maps)
        fclose(maps);
    printf("fmi_harness: %s %s after dlclose\n", so, mapped ? "is still mapped" : "unloaded");
    return j.failed ? 1 : mapped ? 2 : 0;
}
