/*
 * lf_fmi3.c - the FMI 3.0 Co-Simulation entry points over lf_instance (lf_instance.h).
 *
 * State machine of FMI 3.0.1 section 4.5 without event mode: Instantiated -> Initialization Mode ->
 * Step Mode -> Terminated. A discarded step keeps the FMU in Step Mode at the last successful time
 * (lastSuccessfulTime = currentCommunicationPoint), so the importer may retry with a smaller step.
 * Any fmi3Error leaves the instance in an error state (getters, fmi3Reset and fmi3FreeInstance
 * only). Types this FMU has no variables of are refused with fmi3Error.
 */
#include <stdlib.h>
#include <string.h>

#include "lf_fmi3.h"
#include "lf_instance.h"

typedef struct {
    lf_instance base; /* first: an fmi3Instance is an lf_instance */
    fmi3LogMessageCallback logger;
    fmi3InstanceEnvironment env;
} lf_fmi3_instance;

#define ANY_STATE (LFS_INSTANTIATED | LFS_INIT | LFS_STEP | LFS_STEP_FAILED | LFS_TERMINATED | LFS_ERROR)
#define MASK_GET (LFS_INSTANTIATED | LFS_INIT | LFS_STEP | LFS_TERMINATED | LFS_ERROR)
#define MASK_SET (LFS_INSTANTIATED | LFS_INIT | LFS_STEP)

static void emit3(lf_instance *base, int status, const char *category, const char *message)
{
    lf_fmi3_instance *inst = (lf_fmi3_instance *)base;
    if (inst->logger != NULL)
        inst->logger(inst->env, (fmi3Status)status, category, message);
}

#define BEGIN(name, mask)                                                                                    \
    lf_instance *inst = (lf_instance *)instance;                                                             \
    static const char fn[] = name;                                                                           \
    if (inst == NULL)                                                                                        \
        return fmi3Error;                                                                                    \
    if (!lf_inst_allowed(inst, (mask), fn))                                                                  \
        return fmi3Error

#define CHECK_NVALUES()                                                                                      \
    if (nValues != nValueReferences)                                                                         \
    return (fmi3Status)lf_inst_log(inst, LFI_ERROR, "%s: nValues = %zu but nValueReferences = %zu (all "      \
                                   "variables are scalars)", fn, nValues, nValueReferences)

const char *fmi3GetVersion(void) { return LF_FMI3_VERSION; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    BEGIN("fmi3SetDebugLogging", ANY_STATE);
    return (fmi3Status)lf_inst_set_debug_logging(inst, loggingOn, nCategories, categories, fn);
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment env, fmi3LogMessageCallback logMessage)
{
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)loggingOn;
    if (logMessage != NULL)
        logMessage(env, fmi3Error, "logStatusError",
                   "fmi3InstantiateModelExchange: this is a Co-Simulation FMU; Model Exchange is not provided");
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment env, fmi3LogMessageCallback logMessage,
                                               fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)loggingOn;
    (void)clockUpdate;
    (void)lockPreemption;
    (void)unlockPreemption;
    if (logMessage != NULL)
        logMessage(env, fmi3Error, "logStatusError",
                   "fmi3InstantiateScheduledExecution: this is a Co-Simulation FMU; Scheduled Execution is not "
                   "provided");
    return NULL;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment env,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate)
{
    static const char fn[] = "fmi3InstantiateCoSimulation";
    lf_fmi3_instance *inst;
    int status;
    (void)visible;
    (void)earlyReturnAllowed; /* the FMU never returns early; allowing it changes nothing */
    (void)requiredIntermediateVariables;
    (void)intermediateUpdate;
    inst = (lf_fmi3_instance *)lf_inst_alloc(sizeof *inst);
    if (inst == NULL) {
        if (logMessage != NULL)
            logMessage(env, fmi3Error, "logStatusError", "fmi3InstantiateCoSimulation: out of memory");
        return NULL;
    }
    inst->logger = logMessage;
    inst->env = env;
    inst->base.emit = emit3;
    status = lf_inst_init(&inst->base, 3, fn, instanceName, instantiationToken, resourcePath, loggingOn);
    if (status < LFI_ERROR && eventModeUsed)
        status = lf_inst_log(&inst->base, LFI_ERROR, "%s: eventModeUsed = true, but %s has hasEventMode = false",
                             fn, lf_model_identifier);
    if (status < LFI_ERROR && nRequiredIntermediateVariables > 0)
        status = lf_inst_log(&inst->base, LFI_ERROR, "%s: %s provides no intermediate update "
                             "(providesIntermediateUpdate = false)", fn, lf_model_identifier);
    if (status >= LFI_ERROR) {
        lf_inst_free(&inst->base);
        return NULL;
    }
    return inst;
}

void fmi3FreeInstance(fmi3Instance instance)
{
    lf_inst_free((lf_instance *)instance);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    BEGIN("fmi3EnterInitializationMode", LFS_INSTANTIATED);
    (void)toleranceDefined;
    (void)tolerance;
    lf_inst_setup(inst, startTime, stopTimeDefined, stopTime);
    return (fmi3Status)lf_inst_enter_init(inst, fn);
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    BEGIN("fmi3ExitInitializationMode", LFS_INIT);
    return (fmi3Status)lf_inst_exit_init(inst, fn);
}

fmi3Status fmi3Terminate(fmi3Instance instance)
{
    BEGIN("fmi3Terminate", LFS_STEP);
    return (fmi3Status)lf_inst_terminate(inst, fn);
}

fmi3Status fmi3Reset(fmi3Instance instance)
{
    BEGIN("fmi3Reset", ANY_STATE);
    return (fmi3Status)lf_inst_reset(inst, fn);
}

/* ---- getters and setters ---- */

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues)
{
    BEGIN("fmi3GetFloat64", MASK_GET);
    CHECK_NVALUES();
    return (fmi3Status)lf_inst_get_real(inst, valueReferences, nValueReferences, values, fn);
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        fmi3Int32 values[], size_t nValues)
{
    BEGIN("fmi3GetInt32", MASK_GET);
    CHECK_NVALUES();
    return (fmi3Status)lf_inst_get_int(inst, valueReferences, nValueReferences, values, fn);
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Boolean values[], size_t nValues)
{
    size_t i;
    int status = LFI_OK;
    BEGIN("fmi3GetBoolean", MASK_GET);
    CHECK_NVALUES();
    if (nValueReferences > 0 && (valueReferences == NULL || values == NULL))
        return (fmi3Status)lf_inst_log(inst, LFI_ERROR, "%s: NULL value reference or value array", fn);
    for (i = 0; i < nValueReferences; i++) {
        int v = 0;
        int s = lf_inst_get_bool(inst, &valueReferences[i], 1, &v, fn);
        if (s >= LFI_ERROR)
            return (fmi3Status)s;
        values[i] = v != 0;
        status = lf_worst(status, s);
    }
    return (fmi3Status)status;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[], size_t nValues)
{
    BEGIN("fmi3SetFloat64", MASK_SET);
    CHECK_NVALUES();
    return (fmi3Status)lf_inst_set_real(inst, valueReferences, nValueReferences, values, fn);
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        const fmi3Int32 values[], size_t nValues)
{
    BEGIN("fmi3SetInt32", MASK_SET);
    CHECK_NVALUES();
    return (fmi3Status)lf_inst_set_int(inst, valueReferences, nValueReferences, values, fn);
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Boolean values[], size_t nValues)
{
    size_t i;
    BEGIN("fmi3SetBoolean", MASK_SET);
    CHECK_NVALUES();
    if (nValueReferences > 0 && (valueReferences == NULL || values == NULL))
        return (fmi3Status)lf_inst_log(inst, LFI_ERROR, "%s: NULL value reference or value array", fn);
    for (i = 0; i < nValueReferences; i++) {
        int v = values[i] ? 1 : 0;
        int s = lf_inst_set_bool(inst, &valueReferences[i], 1, &v, fn);
        if (s != LFI_OK)
            return (fmi3Status)s;
    }
    return fmi3OK;
}

/* The types this FMU has no variables of. */
#define NO_SUCH_GET(T, ctype)                                                                                \
    fmi3Status fmi3Get##T(fmi3Instance instance, const fmi3ValueReference valueReferences[],                 \
                          size_t nValueReferences, ctype values[], size_t nValues)                           \
    {                                                                                                        \
        BEGIN("fmi3Get" #T, MASK_GET);                                                                       \
        (void)values;                                                                                        \
        (void)nValues;                                                                                       \
        return (fmi3Status)lf_inst_no_such_type(inst, valueReferences, nValueReferences, #T, fn);            \
    }
#define NO_SUCH_SET(T, ctype)                                                                                \
    fmi3Status fmi3Set##T(fmi3Instance instance, const fmi3ValueReference valueReferences[],                 \
                          size_t nValueReferences, const ctype values[], size_t nValues)                     \
    {                                                                                                        \
        BEGIN("fmi3Set" #T, MASK_SET);                                                                       \
        (void)values;                                                                                        \
        (void)nValues;                                                                                       \
        return (fmi3Status)lf_inst_no_such_type(inst, valueReferences, nValueReferences, #T, fn);            \
    }

NO_SUCH_GET(Float32, fmi3Float32)
NO_SUCH_GET(Int8, fmi3Int8)
NO_SUCH_GET(UInt8, fmi3UInt8)
NO_SUCH_GET(Int16, fmi3Int16)
NO_SUCH_GET(UInt16, fmi3UInt16)
NO_SUCH_GET(UInt32, fmi3UInt32)
NO_SUCH_GET(Int64, fmi3Int64)
NO_SUCH_GET(UInt64, fmi3UInt64)
NO_SUCH_GET(String, fmi3String)
NO_SUCH_SET(Float32, fmi3Float32)
NO_SUCH_SET(Int8, fmi3Int8)
NO_SUCH_SET(UInt8, fmi3UInt8)
NO_SUCH_SET(Int16, fmi3Int16)
NO_SUCH_SET(UInt16, fmi3UInt16)
NO_SUCH_SET(UInt32, fmi3UInt32)
NO_SUCH_SET(Int64, fmi3Int64)
NO_SUCH_SET(UInt64, fmi3UInt64)
NO_SUCH_SET(String, fmi3String)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         size_t valueSizes[], fmi3Binary values[], size_t nValues)
{
    BEGIN("fmi3GetBinary", MASK_GET);
    (void)valueSizes;
    (void)values;
    (void)nValues;
    return (fmi3Status)lf_inst_no_such_type(inst, valueReferences, nValueReferences, "Binary", fn);
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         const size_t valueSizes[], const fmi3Binary values[], size_t nValues)
{
    BEGIN("fmi3SetBinary", MASK_SET);
    (void)valueSizes;
    (void)values;
    (void)nValues;
    return (fmi3Status)lf_inst_no_such_type(inst, valueReferences, nValueReferences, "Binary", fn);
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        fmi3Clock values[])
{
    BEGIN("fmi3GetClock", ANY_STATE);
    (void)values;
    return (fmi3Status)lf_inst_no_such_type(inst, valueReferences, nValueReferences, "Clock", fn);
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        const fmi3Clock values[])
{
    BEGIN("fmi3SetClock", ANY_STATE);
    (void)values;
    return (fmi3Status)lf_inst_no_such_type(inst, valueReferences, nValueReferences, "Clock", fn);
}

/* ---- optional capabilities this FMU does not declare ---- */

#define UNSUPPORTED(name, why)                                                                               \
    BEGIN(name, ANY_STATE);                                                                                  \
    return (fmi3Status)lf_inst_unsupported(inst, fn, why)

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference vr, size_t *nDependencies)
{
    (void)vr;
    (void)nDependencies;
    UNSUPPORTED("fmi3GetNumberOfVariableDependencies", "the dependencies are in modelDescription.xml");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[], fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies)
{
    (void)dependent;
    (void)elementIndicesOfDependent;
    (void)independents;
    (void)elementIndicesOfIndependents;
    (void)dependencyKinds;
    (void)nDependencies;
    UNSUPPORTED("fmi3GetVariableDependencies", "the dependencies are in modelDescription.xml");
}

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *state)
{
    (void)state;
    UNSUPPORTED("fmi3GetFMUState", "canGetAndSetFMUState is false");
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState state)
{
    (void)state;
    UNSUPPORTED("fmi3SetFMUState", "canGetAndSetFMUState is false");
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *state)
{
    (void)state;
    UNSUPPORTED("fmi3FreeFMUState", "canGetAndSetFMUState is false");
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState state, size_t *size)
{
    (void)state;
    (void)size;
    UNSUPPORTED("fmi3SerializedFMUStateSize", "canSerializeFMUState is false");
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState state, fmi3Byte serialized[], size_t size)
{
    (void)state;
    (void)serialized;
    (void)size;
    UNSUPPORTED("fmi3SerializeFMUState", "canSerializeFMUState is false");
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serialized[], size_t size,
                                   fmi3FMUState *state)
{
    (void)serialized;
    (void)size;
    (void)state;
    UNSUPPORTED("fmi3DeserializeFMUState", "canSerializeFMUState is false");
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                        size_t nUnknowns, const fmi3ValueReference knowns[], size_t nKnowns,
                                        const fmi3Float64 seed[], size_t nSeed, fmi3Float64 sensitivity[],
                                        size_t nSensitivity)
{
    (void)unknowns;
    (void)nUnknowns;
    (void)knowns;
    (void)nKnowns;
    (void)seed;
    (void)nSeed;
    (void)sensitivity;
    (void)nSensitivity;
    UNSUPPORTED("fmi3GetDirectionalDerivative", "providesDirectionalDerivatives is false");
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity)
{
    (void)unknowns;
    (void)nUnknowns;
    (void)knowns;
    (void)nKnowns;
    (void)seed;
    (void)nSeed;
    (void)sensitivity;
    (void)nSensitivity;
    UNSUPPORTED("fmi3GetAdjointDerivative", "providesAdjointDerivatives is false");
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance)
{
    UNSUPPORTED("fmi3EnterConfigurationMode", "the FMU has no structural parameters");
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance)
{
    UNSUPPORTED("fmi3ExitConfigurationMode", "the FMU has no structural parameters");
}

#define NO_CLOCKS(name) UNSUPPORTED(name, "the FMU has no clocks")

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, fmi3Float64 intervals[],
                                  fmi3IntervalQualifier qualifiers[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)intervals;
    (void)qualifiers;
    NO_CLOCKS("fmi3GetIntervalDecimal");
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[],
                                   fmi3IntervalQualifier qualifiers[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)counters;
    (void)resolutions;
    (void)qualifiers;
    NO_CLOCKS("fmi3GetIntervalFraction");
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, fmi3Float64 shifts[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)shifts;
    NO_CLOCKS("fmi3GetShiftDecimal");
}

fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)counters;
    (void)resolutions;
    NO_CLOCKS("fmi3GetShiftFraction");
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, const fmi3Float64 intervals[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)intervals;
    NO_CLOCKS("fmi3SetIntervalDecimal");
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, const fmi3UInt64 counters[],
                                   const fmi3UInt64 resolutions[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)counters;
    (void)resolutions;
    NO_CLOCKS("fmi3SetIntervalFraction");
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, const fmi3Float64 shifts[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)shifts;
    NO_CLOCKS("fmi3SetShiftDecimal");
}

fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, const fmi3UInt64 counters[],
                                const fmi3UInt64 resolutions[])
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)counters;
    (void)resolutions;
    NO_CLOCKS("fmi3SetShiftFraction");
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance)
{
    UNSUPPORTED("fmi3EvaluateDiscreteStates", "hasEventMode is false");
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime)
{
    (void)discreteStatesNeedUpdate;
    (void)terminateSimulation;
    (void)nominalsOfContinuousStatesChanged;
    (void)valuesOfContinuousStatesChanged;
    (void)nextEventTimeDefined;
    (void)nextEventTime;
    UNSUPPORTED("fmi3UpdateDiscreteStates", "hasEventMode is false");
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance)
{
    UNSUPPORTED("fmi3EnterEventMode", "hasEventMode is false");
}

fmi3Status fmi3EnterStepMode(fmi3Instance instance)
{
    UNSUPPORTED("fmi3EnterStepMode", "hasEventMode is false: fmi3ExitInitializationMode enters Step Mode");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[], fmi3Float64 values[],
                                    size_t nValues)
{
    (void)valueReferences;
    (void)nValueReferences;
    (void)orders;
    (void)values;
    (void)nValues;
    UNSUPPORTED("fmi3GetOutputDerivatives", "maxOutputDerivativeOrder is 0");
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime)
{
    (void)clockReference;
    (void)activationTime;
    UNSUPPORTED("fmi3ActivateModelPartition", "not a Scheduled Execution FMU");
}

/* ---- Model Exchange (not provided) ---- */

#define NOT_ME(name) UNSUPPORTED(name, "a Co-Simulation FMU; Model Exchange is not provided")

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) { NOT_ME("fmi3EnterContinuousTimeMode"); }

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    (void)enterEventMode;
    (void)terminateSimulation;
    NOT_ME("fmi3CompletedIntegratorStep");
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time)
{
    (void)time;
    NOT_ME("fmi3SetTime");
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates)
{
    (void)continuousStates;
    (void)nContinuousStates;
    NOT_ME("fmi3SetContinuousStates");
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates)
{
    (void)derivatives;
    (void)nContinuousStates;
    NOT_ME("fmi3GetContinuousStateDerivatives");
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators)
{
    (void)eventIndicators;
    (void)nEventIndicators;
    NOT_ME("fmi3GetEventIndicators");
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[],
                                   size_t nContinuousStates)
{
    (void)continuousStates;
    (void)nContinuousStates;
    NOT_ME("fmi3GetContinuousStates");
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
                                             size_t nContinuousStates)
{
    (void)nominals;
    (void)nContinuousStates;
    NOT_ME("fmi3GetNominalsOfContinuousStates");
}

/* The co-simulation model exposes no continuous states and no event indicators. */
fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators)
{
    BEGIN("fmi3GetNumberOfEventIndicators", ANY_STATE);
    if (nEventIndicators == NULL)
        return (fmi3Status)lf_inst_log(inst, LFI_ERROR, "%s: NULL argument", fn);
    *nEventIndicators = 0;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates)
{
    BEGIN("fmi3GetNumberOfContinuousStates", ANY_STATE);
    if (nContinuousStates == NULL)
        return (fmi3Status)lf_inst_log(inst, LFI_ERROR, "%s: NULL argument", fn);
    *nContinuousStates = 0;
    return fmi3OK;
}

/* ---- stepping ---- */

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime)
{
    int status;
    BEGIN("fmi3DoStep", LFS_STEP);
    (void)noSetFMUStatePriorToCurrentPoint;
    if (eventHandlingNeeded == NULL || terminateSimulation == NULL || earlyReturn == NULL ||
        lastSuccessfulTime == NULL)
        return (fmi3Status)lf_inst_log(inst, LFI_ERROR, "%s: NULL output argument", fn);
    status = lf_inst_do_step(inst, currentCommunicationPoint, communicationStepSize, fn);
    *eventHandlingNeeded = false;
    *terminateSimulation = false;
    *earlyReturn = false;
    *lastSuccessfulTime = inst->last_successful_time;
    return (fmi3Status)status;
}
