/* Status messages and names, from the single WT_STATUS_MAP table. */
#include "wavetex.h"

#define WT_STATUS_MESSAGE_ENTRY(name, msg) msg,
#define WT_STATUS_NAME_ENTRY(name, msg) #name,
static const char *const status_messages[] = { WT_STATUS_MAP(WT_STATUS_MESSAGE_ENTRY) };
static const char *const status_names[] = { WT_STATUS_MAP(WT_STATUS_NAME_ENTRY) };

const char *wt_status_string(wt_status status)
{
    if ((int)status < 0 || status >= WT_STATUS_COUNT)
        return "unknown status";
    return status_messages[status];
}

const char *wt_status_name(wt_status status)
{
    if ((int)status < 0 || status >= WT_STATUS_COUNT)
        return "UNKNOWN";
    return status_names[status];
}

const char *wt_version_string(void)
{
    return WT_VERSION_STRING;
}

int wt_version_number(void)
{
    return WT_VERSION_NUMBER;
}
