/*
 * lf_fmi2.c - the FMI 2.0 Co-Simulation entry points over lf_instance (lf_instance.h).
 *
 * State machine of FMI 2.0.4 section 4.2.4 (Co-Simulation): instantiated -> initializationMode ->
 * stepComplete (-> stepFailed after a discarded step) -> terminated; any fmi2Error leaves the
 * instance in the error state, where only getters (for diagnosis), fmi2Reset and fmi2FreeInstance
 * are accepted. A call in a state the standard does not allow returns fmi2Error with a message.
 */
#include <stdlib.h>
#include <string.h>

#include "lf_fmi2.h"
#include "lf_instance.h"

typedef struct {
    lf_instance base; /* first: an fmi2Component is an lf_instance */
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment env;
} lf_fmi2_instance;

/* States in which the standard allows each group of calls. */
#define ANY_STATE (LFS_INSTANTIATED | LFS_INIT | LFS_STEP | LFS_STEP_FAILED | LFS_TERMINATED | LFS_ERROR)
#define MASK_GET (LFS_INIT | LFS_STEP | LFS_STEP_FAILED | LFS_TERMINATED | LFS_ERROR)
#define MASK_SET_REAL (LFS_INSTANTIATED | LFS_INIT | LFS_STEP)
#define MASK_SET_OTHER (LFS_INSTANTIATED | LFS_INIT | LFS_STEP)
#define MASK_STATUS (LFS_STEP | LFS_STEP_FAILED | LFS_TERMINATED)

/* The FMI 2.0 logger takes a printf format: escape every '%' of the finished message. */
static void emit2(lf_instance *base, int status, const char *category, const char *message)
{
    lf_fmi2_instance *inst = (lf_fmi2_instance *)base;
    char escaped[2048];
    size_t i = 0;
    if (inst->logger == NULL)
        return;
    for (; *message != '\0' && i + 2 < sizeof escaped; message++) {
        if (*message == '%')
            escaped[i++] = '%';
        escaped[i++] = *message;
    }
    escaped[i] = '\0';
    inst->logger(inst->env, base->name, (fmi2Status)status, category, escaped);
}

#define BEGIN(name, mask)                                                                                    \
    lf_instance *inst = (lf_instance *)c;                                                                    \
    static const char fn[] = name;                                                                           \
    if (inst == NULL)                                                                                        \
        return fmi2Error;                                                                                    \
    if (!lf_inst_allowed(inst, (mask), fn))                                                                  \
        return fmi2Error

const char *fmi2GetTypesPlatform(void) { return LF_FMI2_TYPES_PLATFORM; }
const char *fmi2GetVersion(void) { return LF_FMI2_VERSION; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    BEGIN("fmi2SetDebugLogging", ANY_STATE);
    return (fmi2Status)lf_inst_set_debug_logging(inst, loggingOn, nCategories, categories, fn);
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
    static const char fn[] = "fmi2Instantiate";
    lf_fmi2_instance *inst;
    int status;
    (void)visible;
    if (functions == NULL || functions->logger == NULL)
        return NULL; /* the standard requires a logger; without one there is no way to say why */
    inst = (lf_fmi2_instance *)lf_inst_alloc(sizeof *inst);
    if (inst == NULL) {
        functions->logger(functions->componentEnvironment, instanceName, fmi2Error, "logStatusError",
                          "fmi2Instantiate: out of memory");
        return NULL;
    }
    inst->logger = functions->logger;
    inst->env = functions->componentEnvironment;
    inst->base.emit = emit2;
    status = lf_inst_init(&inst->base, 2, fn, instanceName, fmuGUID, fmuResourceLocation, loggingOn);
    if (status < LFI_ERROR && fmuType != fmi2CoSimulation)
        status = lf_inst_log(&inst->base, LFI_ERROR, "%s: %s is a Co-Simulation FMU; Model Exchange (fmuType %d) "
                             "is not provided", fn, lf_model_identifier, (int)fmuType);
    if (status < LFI_ERROR && fmuResourceLocation != NULL && fmuResourceLocation[0] != '\0' &&
        strncmp(fmuResourceLocation, "file:", 5) != 0)
        lf_inst_log(&inst->base, LFI_WARNING, "%s: fmuResourceLocation '%s' is not a file: URI (ignored; this "
                    "FMU needs no resources)", fn, fmuResourceLocation);
    if (status >= LFI_ERROR) {
        lf_inst_free(&inst->base);
        return NULL;
    }
    return inst;
}

void fmi2FreeInstance(fmi2Component c)
{
    lf_inst_free((lf_instance *)c);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    BEGIN("fmi2SetupExperiment", LFS_INSTANTIATED);
    (void)toleranceDefined;
    (void)tolerance;
    lf_inst_setup(inst, startTime, stopTimeDefined, stopTime);
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    BEGIN("fmi2EnterInitializationMode", LFS_INSTANTIATED);
    return (fmi2Status)lf_inst_enter_init(inst, fn);
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    BEGIN("fmi2ExitInitializationMode", LFS_INIT);
    return (fmi2Status)lf_inst_exit_init(inst, fn);
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    BEGIN("fmi2Terminate", LFS_STEP | LFS_STEP_FAILED);
    return (fmi2Status)lf_inst_terminate(inst, fn);
}

fmi2Status fmi2Reset(fmi2Component c)
{
    BEGIN("fmi2Reset", ANY_STATE);
    return (fmi2Status)lf_inst_reset(inst, fn);
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    BEGIN("fmi2GetReal", MASK_GET);
    return (fmi2Status)lf_inst_get_real(inst, vr, nvr, value, fn);
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{
    BEGIN("fmi2GetInteger", MASK_GET);
    return (fmi2Status)lf_inst_get_int(inst, vr, nvr, value, fn);
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{
    BEGIN("fmi2GetBoolean", MASK_GET);
    return (fmi2Status)lf_inst_get_bool(inst, vr, nvr, value, fn);
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{
    BEGIN("fmi2GetString", MASK_GET);
    (void)value;
    return (fmi2Status)lf_inst_no_such_type(inst, vr, nvr, "String", fn);
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    BEGIN("fmi2SetReal", MASK_SET_REAL);
    return (fmi2Status)lf_inst_set_real(inst, vr, nvr, value, fn);
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
{
    BEGIN("fmi2SetInteger", MASK_SET_OTHER);
    return (fmi2Status)lf_inst_set_int(inst, vr, nvr, value, fn);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
{
    BEGIN("fmi2SetBoolean", MASK_SET_OTHER);
    return (fmi2Status)lf_inst_set_bool(inst, vr, nvr, value, fn);
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{
    BEGIN("fmi2SetString", MASK_SET_OTHER);
    (void)value;
    return (fmi2Status)lf_inst_no_such_type(inst, vr, nvr, "String", fn);
}

/* ---- optional capabilities this FMU does not declare (canGetAndSetFMUstate="false", ...) ---- */

#define UNSUPPORTED(name, why)                                                                               \
    BEGIN(name, ANY_STATE);                                                                                  \
    return (fmi2Status)lf_inst_unsupported(inst, fn, why)

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state)
{
    (void)state;
    UNSUPPORTED("fmi2GetFMUstate", "canGetAndSetFMUstate is false");
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state)
{
    (void)state;
    UNSUPPORTED("fmi2SetFMUstate", "canGetAndSetFMUstate is false");
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state)
{
    (void)state;
    UNSUPPORTED("fmi2FreeFMUstate", "canGetAndSetFMUstate is false");
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size)
{
    (void)state;
    (void)size;
    UNSUPPORTED("fmi2SerializedFMUstateSize", "canSerializeFMUstate is false");
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte serialized[], size_t size)
{
    (void)state;
    (void)serialized;
    (void)size;
    UNSUPPORTED("fmi2SerializeFMUstate", "canSerializeFMUstate is false");
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serialized[], size_t size, fmi2FMUstate *state)
{
    (void)state;
    (void)serialized;
    (void)size;
    UNSUPPORTED("fmi2DeSerializeFMUstate", "canSerializeFMUstate is false");
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown[], size_t nUnknown,
                                        const fmi2ValueReference vKnown[], size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[])
{
    (void)vUnknown;
    (void)nUnknown;
    (void)vKnown;
    (void)nKnown;
    (void)dvKnown;
    (void)dvUnknown;
    UNSUPPORTED("fmi2GetDirectionalDerivative", "providesDirectionalDerivative is false");
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    UNSUPPORTED("fmi2SetRealInputDerivatives", "canInterpolateInputs is false");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    UNSUPPORTED("fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder is 0");
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    UNSUPPORTED("fmi2CancelStep", "fmi2DoStep never returns fmi2Pending");
}

/* ---- stepping ---- */

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    int status;
    BEGIN("fmi2DoStep", LFS_STEP);
    (void)noSetFMUStatePriorToCurrentPoint;
    status = lf_inst_do_step(inst, currentCommunicationPoint, communicationStepSize, fn);
    if (status == LFI_DISCARD) {
        /* FMI 2.0: a discarded step leads to stepFailed; the FMU cannot go on without
         * fmi2SetFMUstate, which it does not offer, so it asks the master to terminate. */
        inst->state = LFS_STEP_FAILED;
        inst->terminate_requested = 1;
    }
    return (fmi2Status)status;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    BEGIN("fmi2GetStatus", MASK_STATUS);
    (void)s;
    (void)value;
    /* fmi2DoStepStatus is only defined while a step is pending; this FMU never returns fmi2Pending */
    return (fmi2Status)lf_inst_log(inst, LFI_DISCARD, "%s: no asynchronous step is pending", fn);
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    BEGIN("fmi2GetRealStatus", MASK_STATUS);
    if (s != fmi2LastSuccessfulTime || value == NULL)
        return (fmi2Status)lf_inst_log(inst, LFI_DISCARD, "%s: only fmi2LastSuccessfulTime is available", fn);
    *value = inst->last_successful_time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    BEGIN("fmi2GetIntegerStatus", MASK_STATUS);
    (void)s;
    (void)value;
    return (fmi2Status)lf_inst_log(inst, LFI_DISCARD, "%s: no Integer status is defined", fn);
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    BEGIN("fmi2GetBooleanStatus", MASK_STATUS);
    if (s != fmi2Terminated || value == NULL)
        return (fmi2Status)lf_inst_log(inst, LFI_DISCARD, "%s: only fmi2Terminated is available", fn);
    *value = inst->terminate_requested ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    BEGIN("fmi2GetStringStatus", MASK_STATUS);
    (void)s;
    (void)value;
    return (fmi2Status)lf_inst_log(inst, LFI_DISCARD, "%s: no asynchronous step is pending", fn);
}
