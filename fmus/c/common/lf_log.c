/* lf_log.c - formatted messages through an lf_logger (see lf_model.h). */
#include <stdarg.h>
#include <stdio.h>

#include "lf_model.h"

lf_status lf_log(const lf_logger *logger, lf_status status, const char *fmt, ...)
{
    char message[1024];
    va_list args;

    if (logger == NULL || logger->log == NULL)
        return status;
    va_start(args, fmt);
    vsnprintf(message, sizeof message, fmt, args);
    va_end(args);
    logger->log(logger->env, (int)status, message);
    return status;
}
