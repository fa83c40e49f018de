/*
 * lf_vars_table.h - the generated variable table (model_vars.c) as the FMI layer sees it.
 *
 * fmus/codegen.py writes one model_vars.c per FMU build from the model's variables.yaml (with the
 * build's start-value overrides); the layer reads and writes struct lf_vars only through this table,
 * so the layer itself does not depend on the model.
 */
#ifndef LF_VARS_TABLE_H
#define LF_VARS_TABLE_H

#include <stddef.h>

typedef enum { LF_TYPE_REAL = 0, LF_TYPE_INTEGER = 1, LF_TYPE_BOOLEAN = 2 } lf_var_type;

typedef enum {
    LF_CAUSALITY_PARAMETER = 0,
    LF_CAUSALITY_CALCULATED_PARAMETER = 1,
    LF_CAUSALITY_INPUT = 2,
    LF_CAUSALITY_OUTPUT = 3,
    LF_CAUSALITY_LOCAL = 4
} lf_var_causality;

typedef enum {
    LF_VARIABILITY_CONSTANT = 0,
    LF_VARIABILITY_FIXED = 1,
    LF_VARIABILITY_TUNABLE = 2,
    LF_VARIABILITY_DISCRETE = 3,
    LF_VARIABILITY_CONTINUOUS = 4
} lf_var_variability;

typedef struct {
    unsigned int vr;       /* value reference: entry i has vr i + 1 (vr 0 is the independent `time`) */
    const char *name;
    int type;              /* lf_var_type */
    int causality;         /* lf_var_causality */
    int variability;       /* lf_var_variability */
    size_t offset;         /* offsetof(struct lf_vars, <name>) */
    int has_start;         /* 1 if the variable has a start value (parameters, inputs, constants) */
    double start;          /* the start value (Integer/Boolean values are exact in a double) */
} lf_var_info;

extern const lf_var_info lf_var_table[];
extern const size_t lf_var_count;           /* entries in lf_var_table */
extern const size_t lf_vars_size;           /* sizeof(struct lf_vars) */
extern const char lf_model_identifier[];    /* LF_MODEL_IDENTIFIER */
extern const char lf_instantiation_token[]; /* GUID (FMI 2.0) / instantiationToken (FMI 3.0) */

#endif /* LF_VARS_TABLE_H */
