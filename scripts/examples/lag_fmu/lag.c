/* Minimal FMI 2.0 Co-Simulation FMU used only to exercise the Python
 * importers (fmpy, libcosimpy) before the Rust FMUs exist.
 * First-order lag  dx/dt = (u - x)/tau,  y = k*x, explicit Euler per doStep. */
#include <stdlib.h>
#include <string.h>
#include <stdio.h>
#include "fmi2Functions.h"

enum { VR_U = 0, VR_Y = 1, VR_K = 2, VR_TAU = 3, VR_X = 4, NVR = 5 };

typedef struct {
    double r[NVR];
    double time;
    fmi2CallbackFunctions cb;
    char name[256];
    int logging;
} Inst;

static void logmsg(Inst *c, fmi2Status st, const char *cat, const char *msg) {
    if (c->cb.logger) c->cb.logger(c->cb.componentEnvironment, c->name, st, cat, "%s", msg);
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String loc,
                              const fmi2CallbackFunctions *cb, fmi2Boolean vis, fmi2Boolean logOn) {
    (void)loc; (void)vis;
    if (type != fmi2CoSimulation || strcmp(guid, "{6f3c2c1e-8a9b-4d7e-9a51-1a2b3c4d5e6f}") != 0) return NULL;
    Inst *c = calloc(1, sizeof *c);
    if (!c) return NULL;
    c->cb = *cb;
    strncpy(c->name, name ? name : "lag", sizeof c->name - 1);
    c->logging = logOn;
    c->r[VR_K] = 2.0; c->r[VR_TAU] = 0.1;
    logmsg(c, fmi2OK, "logAll", "instantiated");
    return c;
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)n; (void)cats; ((Inst *)c)->logging = on; return fmi2OK;
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real t0,
                               fmi2Boolean stopDef, fmi2Real tstop) {
    (void)tolDef; (void)tol; (void)stopDef; (void)tstop; ((Inst *)c)->time = t0; return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Inst *i = c; i->r[VR_Y] = i->r[VR_K] * i->r[VR_X]; return fmi2OK;
}
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) {
    Inst *i = c; memset(i->r, 0, sizeof i->r); i->r[VR_K] = 2.0; i->r[VR_TAU] = 0.1; i->time = 0; return fmi2OK;
}
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Inst *i = c;
    for (size_t j = 0; j < n; j++) { if (vr[j] >= NVR) return fmi2Error; v[j] = i->r[vr[j]]; }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Inst *i = c;
    for (size_t j = 0; j < n; j++) {
        if (vr[j] >= NVR || vr[j] == VR_Y) { logmsg(i, fmi2Error, "logStatusError", "bad vr"); return fmi2Error; }
        i->r[vr[j]] = v[j];
    }
    return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }

/* FMU state: a heap copy of Inst */
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) {
    if (!*s) *s = malloc(sizeof(Inst));
    memcpy(*s, c, sizeof(Inst)); return fmi2OK;
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
    Inst *i = c; Inst *st = s; memcpy(i->r, st->r, sizeof i->r); i->time = st->time; return fmi2OK;
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c; free(*s); *s = NULL; return fmi2OK; }
#define SER_SIZE (sizeof(double) * (NVR + 1))
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *sz) { (void)c; (void)s; *sz = SER_SIZE; return fmi2OK; }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t sz) {
    (void)c; Inst *st = s; if (sz < SER_SIZE) return fmi2Error;
    memcpy(b, st->r, sizeof st->r); memcpy(b + sizeof st->r, &st->time, sizeof(double)); return fmi2OK;
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t sz, fmi2FMUstate *s) {
    if (sz < SER_SIZE) return fmi2Error;
    Inst *st = malloc(sizeof(Inst)); memcpy(st, c, sizeof(Inst));
    memcpy(st->r, b, sizeof st->r); memcpy(&st->time, b + sizeof st->r, sizeof(double));
    *s = st; return fmi2OK;
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference a[], size_t na, const fmi2ValueReference b[], size_t nb, const fmi2Real dv[], fmi2Real d[]) {
    (void)c; (void)a; (void)na; (void)b; (void)nb; (void)dv; (void)d; return fmi2Error;
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], const fmi2Real v[]) { (void)c; (void)vr; (void)n; (void)o; (void)v; return fmi2Error; }
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], fmi2Real v[]) { (void)c; (void)vr; (void)n; (void)o; (void)v; return fmi2Error; }

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noPrior) {
    (void)noPrior; Inst *i = c;
    if (h <= 0) { logmsg(i, fmi2Error, "logStatusError", "non-positive step"); return fmi2Error; }
    i->r[VR_X] += h * (i->r[VR_U] - i->r[VR_X]) / i->r[VR_TAU];
    i->r[VR_Y] = i->r[VR_K] * i->r[VR_X];
    i->time = t + h;
    if (i->logging) { char m[128]; snprintf(m, sizeof m, "t=%g y=%g", i->time, i->r[VR_Y]); logmsg(i, fmi2OK, "logAll", m); }
    return fmi2OK;
}
fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v) { (void)c; (void)k; *v = fmi2OK; return fmi2OK; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v) { Inst *i = c; if (k == fmi2LastSuccessfulTime) { *v = i->time; return fmi2OK; } return fmi2Discard; }
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v) { (void)c; (void)k; (void)v; return fmi2Discard; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v) { (void)c; (void)k; (void)v; return fmi2Discard; }
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v) { (void)c; (void)k; (void)v; return fmi2Discard; }
