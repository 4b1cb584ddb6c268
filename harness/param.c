/* param.c: declared plugin parameters (param.h). */
#include "param.h"

#include "hx.h"
#include "num.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int hx_param_index(const hx_param *ps, int n, const char *name)
{
    for (int k = 0; k < n; k++)
        if (strcmp(ps[k].name, name) == 0)
            return k;
    return -1;
}

void hx_param_defaults(const hx_param *ps, int n, double *vals)
{
    for (int k = 0; k < n; k++)
        vals[k] = ps[k].def;
}

void hx_param_valid(const hx_param *p, char *buf, size_t cap)
{
    size_t len = 0;
    buf[0] = '\0';
    switch (p->type) {
    case HX_PARAM_ENUM:
        for (int k = 0; p->choices[k] && len + 1 < cap; k++)
            len += (size_t) snprintf(buf + len, cap - len, "%s%s", k ? " | " : "", p->choices[k]);
        break;
    case HX_PARAM_INT:
        snprintf(buf, cap, "an integer in [%.0f, %.0f]", p->lo, p->hi);
        break;
    case HX_PARAM_REAL:
        if (isinf(p->hi))
            snprintf(buf, cap, "a number in [%g, inf)", p->lo);
        else
            snprintf(buf, cap, "a number in [%g, %g]", p->lo, p->hi);
        break;
    }
}

int hx_param_parse(const char *owner, const hx_param *p, const char *text, double *v)
{
    int bad = 0;
    if (p->type == HX_PARAM_ENUM) {
        int k = 0;
        while (p->choices[k] && strcmp(p->choices[k], text) != 0)
            k++;
        bad = !p->choices[k];
        if (!bad)
            *v = k;
    } else if (p->type == HX_PARAM_INT) {
        long x;
        bad = p->lo < -2e9 || p->hi > 2e9 || num_long_q(text, (long) p->lo, (long) p->hi, &x);
        if (!bad)
            *v = (double) x;
    } else {
        bad = num_double_q(text, p->lo, p->hi, v);
    }
    if (bad) {
        char valid[256];
        hx_param_valid(p, valid, sizeof valid);
        char sh[160];
        HX_ERROR(HX_EINVAL, "%s: %s = '%s' is not valid; valid: %s", owner, p->name, num_shown(text, sh, sizeof sh),
                 valid);
    }
    return HX_OK;
}

int hx_param_apply(const char *owner, const hx_param *ps, int n, const char *spec, double *vals)
{
    if (!spec || !*spec)
        return HX_OK;
    char buf[1024];
    if (strlen(spec) >= sizeof buf)
        HX_ERROR(HX_EINVAL, "%s: parameter list longer than %zu characters", owner, sizeof buf - 1);
    snprintf(buf, sizeof buf, "%s", spec);
    int seen[64] = {0};
    char sh[160];
    for (char *save = NULL, *t = strtok_r(buf, " \t,", &save); t; t = strtok_r(NULL, " \t,", &save)) {
        char *eq = strchr(t, '=');
        if (!eq || eq == t)
            HX_ERROR(HX_EINVAL, "%s: '%s' is not name=value", owner, num_shown(t, sh, sizeof sh));
        *eq = '\0';
        int k = hx_param_index(ps, n, t);
        if (k < 0) {
            char list[512] = "";
            size_t len = 0;
            for (int j = 0; j < n && len + 1 < sizeof list; j++)
                len += (size_t) snprintf(list + len, sizeof list - len, "%s%s", j ? " " : "", ps[j].name);
            HX_ERROR(HX_EINVAL, "%s: unknown parameter '%s'; valid: %s", owner, num_shown(t, sh, sizeof sh),
                     n ? list : "none");
        }
        if (k < 64 && seen[k]++)
            HX_ERROR(HX_EINVAL, "%s: parameter '%s' given twice", owner, num_shown(t, sh, sizeof sh));
        if (hx_param_parse(owner, &ps[k], eq + 1, &vals[k]))
            return HX_EINVAL;
    }
    return HX_OK;
}

void hx_param_format(const hx_param *p, double v, char *buf, size_t cap)
{
    if (p->type == HX_PARAM_ENUM) {
        int k = (int) v, n = 0;
        while (p->choices[n])
            n++;
        snprintf(buf, cap, "%s", k >= 0 && k < n ? p->choices[k] : "?");
    } else {
        snprintf(buf, cap, "%.9g", v);
    }
}
