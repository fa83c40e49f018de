/*
 * lf_fmi3.h - ligafab's own declarations of the FMI 3.0 types and of the common and
 * Co-Simulation entry points, written from the FMI 3.0.1 standard (chapters 2.2-2.3 and 4) with
 * the standard's names and binary layout (x86_64 Linux). Model Exchange and Scheduled Execution
 * are not implemented (their functions exist, because importers bind every symbol, and refuse).
 */
#ifndef LF_FMI3_H
#define LF_FMI3_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__)
#define LF_FMI_EXPORT __attribute__((visibility("default")))
#else
#define LF_FMI_EXPORT
#endif

#define LF_FMI3_VERSION "3.0"

typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef float fmi3Float32;
typedef double fmi3Float64;
typedef int8_t fmi3Int8;
typedef uint8_t fmi3UInt8;
typedef int16_t fmi3Int16;
typedef uint16_t fmi3UInt16;
typedef int32_t fmi3Int32;
typedef uint32_t fmi3UInt32;
typedef int64_t fmi3Int64;
typedef uint64_t fmi3UInt64;
typedef bool fmi3Boolean;
typedef char fmi3Char;
typedef const fmi3Char *fmi3String;
typedef uint8_t fmi3Byte;
typedef const fmi3Byte *fmi3Binary;
typedef bool fmi3Clock;

typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef enum { fmi3Independent, fmi3Constant, fmi3Fixed, fmi3Tunable, fmi3Discrete, fmi3Dependent }
    fmi3DependencyKind;
typedef enum { fmi3IntervalNotYetKnown, fmi3IntervalUnchanged, fmi3IntervalChanged } fmi3IntervalQualifier;

/* The message is plain text (no format). */
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                                       fmi3String message);
typedef void (*fmi3ClockUpdateCallback)(fmi3InstanceEnvironment env);
typedef void (*fmi3IntermediateUpdateCallback)(fmi3InstanceEnvironment env, fmi3Float64 intermediateUpdateTime,
                                               fmi3Boolean intermediateVariableSetRequested,
                                               fmi3Boolean intermediateVariableGetAllowed,
                                               fmi3Boolean intermediateStepFinished, fmi3Boolean canReturnEarly,
                                               fmi3Boolean *earlyReturnRequested, fmi3Float64 *earlyReturnTime);
typedef void (*fmi3LockPreemptionCallback)(void);
typedef void (*fmi3UnlockPreemptionCallback)(void);

#define LF_FMI3_VR_ARGS fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences
#define LF_FMI3_GET(T, ctype) \
    LF_FMI_EXPORT fmi3Status fmi3Get##T(LF_FMI3_VR_ARGS, ctype values[], size_t nValues)
#define LF_FMI3_SET(T, ctype) \
    LF_FMI_EXPORT fmi3Status fmi3Set##T(LF_FMI3_VR_ARGS, const ctype values[], size_t nValues)

/* ---- common functions ---- */
LF_FMI_EXPORT const char *fmi3GetVersion(void);
LF_FMI_EXPORT fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                                             const fmi3String categories[]);
LF_FMI_EXPORT fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                                        fmi3String resourcePath, fmi3Boolean visible,
                                                        fmi3Boolean loggingOn, fmi3InstanceEnvironment env,
                                                        fmi3LogMessageCallback logMessage);
LF_FMI_EXPORT fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath, fmi3Boolean visible,
    fmi3Boolean loggingOn, fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
    const fmi3ValueReference requiredIntermediateVariables[], size_t nRequiredIntermediateVariables,
    fmi3InstanceEnvironment env, fmi3LogMessageCallback logMessage,
    fmi3IntermediateUpdateCallback intermediateUpdate);
LF_FMI_EXPORT fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath, fmi3Boolean visible,
    fmi3Boolean loggingOn, fmi3InstanceEnvironment env, fmi3LogMessageCallback logMessage,
    fmi3ClockUpdateCallback clockUpdate, fmi3LockPreemptionCallback lockPreemption,
    fmi3UnlockPreemptionCallback unlockPreemption);
LF_FMI_EXPORT void fmi3FreeInstance(fmi3Instance instance);
LF_FMI_EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                                     fmi3Float64 tolerance, fmi3Float64 startTime,
                                                     fmi3Boolean stopTimeDefined, fmi3Float64 stopTime);
LF_FMI_EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance instance);
LF_FMI_EXPORT fmi3Status fmi3EnterEventMode(fmi3Instance instance);
LF_FMI_EXPORT fmi3Status fmi3Terminate(fmi3Instance instance);
LF_FMI_EXPORT fmi3Status fmi3Reset(fmi3Instance instance);

LF_FMI3_GET(Float32, fmi3Float32);
LF_FMI3_GET(Float64, fmi3Float64);
LF_FMI3_GET(Int8, fmi3Int8);
LF_FMI3_GET(UInt8, fmi3UInt8);
LF_FMI3_GET(Int16, fmi3Int16);
LF_FMI3_GET(UInt16, fmi3UInt16);
LF_FMI3_GET(Int32, fmi3Int32);
LF_FMI3_GET(UInt32, fmi3UInt32);
LF_FMI3_GET(Int64, fmi3Int64);
LF_FMI3_GET(UInt64, fmi3UInt64);
LF_FMI3_GET(Boolean, fmi3Boolean);
LF_FMI3_GET(String, fmi3String);
LF_FMI_EXPORT fmi3Status fmi3GetBinary(LF_FMI3_VR_ARGS, size_t valueSizes[], fmi3Binary values[], size_t nValues);
LF_FMI_EXPORT fmi3Status fmi3GetClock(LF_FMI3_VR_ARGS, fmi3Clock values[]);
LF_FMI3_SET(Float32, fmi3Float32);
LF_FMI3_SET(Float64, fmi3Float64);
LF_FMI3_SET(Int8, fmi3Int8);
LF_FMI3_SET(UInt8, fmi3UInt8);
LF_FMI3_SET(Int16, fmi3Int16);
LF_FMI3_SET(UInt16, fmi3UInt16);
LF_FMI3_SET(Int32, fmi3Int32);
LF_FMI3_SET(UInt32, fmi3UInt32);
LF_FMI3_SET(Int64, fmi3Int64);
LF_FMI3_SET(UInt64, fmi3UInt64);
LF_FMI3_SET(Boolean, fmi3Boolean);
LF_FMI3_SET(String, fmi3String);
LF_FMI_EXPORT fmi3Status fmi3SetBinary(LF_FMI3_VR_ARGS, const size_t valueSizes[], const fmi3Binary values[],
                                       size_t nValues);
LF_FMI_EXPORT fmi3Status fmi3SetClock(LF_FMI3_VR_ARGS, const fmi3Clock values[]);

LF_FMI_EXPORT fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference vr,
                                                             size_t *nDependencies);
LF_FMI_EXPORT fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                                     size_t elementIndicesOfDependent[],
                                                     fmi3ValueReference independents[],
                                                     size_t elementIndicesOfIndependents[],
                                                     fmi3DependencyKind dependencyKinds[], size_t nDependencies);
LF_FMI_EXPORT fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *state);
LF_FMI_EXPORT fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState state);
LF_FMI_EXPORT fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *state);
LF_FMI_EXPORT fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState state, size_t *size);
LF_FMI_EXPORT fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState state, fmi3Byte serialized[],
                                               size_t size);
LF_FMI_EXPORT fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serialized[], size_t size,
                                                 fmi3FMUState *state);
LF_FMI_EXPORT fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                                      size_t nUnknowns, const fmi3ValueReference knowns[],
                                                      size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                                      fmi3Float64 sensitivity[], size_t nSensitivity);
LF_FMI_EXPORT fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                                  size_t nUnknowns, const fmi3ValueReference knowns[],
                                                  size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                                  fmi3Float64 sensitivity[], size_t nSensitivity);
LF_FMI_EXPORT fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance);
LF_FMI_EXPORT fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance);
LF_FMI_EXPORT fmi3Status fmi3GetIntervalDecimal(LF_FMI3_VR_ARGS, fmi3Float64 intervals[],
                                                fmi3IntervalQualifier qualifiers[]);
LF_FMI_EXPORT fmi3Status fmi3GetIntervalFraction(LF_FMI3_VR_ARGS, fmi3UInt64 counters[], fmi3UInt64 resolutions[],
                                                 fmi3IntervalQualifier qualifiers[]);
LF_FMI_EXPORT fmi3Status fmi3GetShiftDecimal(LF_FMI3_VR_ARGS, fmi3Float64 shifts[]);
LF_FMI_EXPORT fmi3Status fmi3GetShiftFraction(LF_FMI3_VR_ARGS, fmi3UInt64 counters[], fmi3UInt64 resolutions[]);
LF_FMI_EXPORT fmi3Status fmi3SetIntervalDecimal(LF_FMI3_VR_ARGS, const fmi3Float64 intervals[]);
LF_FMI_EXPORT fmi3Status fmi3SetIntervalFraction(LF_FMI3_VR_ARGS, const fmi3UInt64 counters[],
                                                 const fmi3UInt64 resolutions[]);
LF_FMI_EXPORT fmi3Status fmi3SetShiftDecimal(LF_FMI3_VR_ARGS, const fmi3Float64 shifts[]);
LF_FMI_EXPORT fmi3Status fmi3SetShiftFraction(LF_FMI3_VR_ARGS, const fmi3UInt64 counters[],
                                              const fmi3UInt64 resolutions[]);
LF_FMI_EXPORT fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance);
LF_FMI_EXPORT fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                                  fmi3Boolean *terminateSimulation,
                                                  fmi3Boolean *nominalsOfContinuousStatesChanged,
                                                  fmi3Boolean *valuesOfContinuousStatesChanged,
                                                  fmi3Boolean *nextEventTimeDefined, fmi3Float64 *nextEventTime);

/* ---- Model Exchange functions: exported because importers bind every fmi3 symbol; they refuse ---- */
LF_FMI_EXPORT fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance);
LF_FMI_EXPORT fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                                     fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation);
LF_FMI_EXPORT fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time);
LF_FMI_EXPORT fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                                 size_t nContinuousStates);
LF_FMI_EXPORT fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                                           size_t nContinuousStates);
LF_FMI_EXPORT fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[],
                                                size_t nEventIndicators);
LF_FMI_EXPORT fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[],
                                                 size_t nContinuousStates);
LF_FMI_EXPORT fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
                                                           size_t nContinuousStates);
LF_FMI_EXPORT fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators);
LF_FMI_EXPORT fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates);

/* ---- Co-Simulation functions ---- */
LF_FMI_EXPORT fmi3Status fmi3EnterStepMode(fmi3Instance instance);
LF_FMI_EXPORT fmi3Status fmi3GetOutputDerivatives(LF_FMI3_VR_ARGS, const fmi3Int32 orders[], fmi3Float64 values[],
                                                  size_t nValues);
LF_FMI_EXPORT fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                                    fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                    fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime);
LF_FMI_EXPORT fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                                    fmi3Float64 activationTime);

#ifdef __cplusplus
}
#endif

#endif /* LF_FMI3_H */
