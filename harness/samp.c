/* samp.c: the sampler registry, noise, and the one entry point samp_mesh (samp.h). */
#include "samp.h"

#include "hx.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define SAMP(id) extern const sampler samp_##id;
#include "samplers/list.h"
#undef SAMP

const sampler *const samp_registry[] = {
#define SAMP(id) &samp_##id,
#include "samplers/list.h"
#undef SAMP
    NULL};

const char *const samp_diagonal_names[] = {"main", "anti", "alternate", "shortest", NULL};

const sampler *samp_find(const char *name)
{
    for (int k = 0; samp_registry[k]; k++)
        if (strcmp(samp_registry[k]->name, name) == 0)
            return samp_registry[k];
    return NULL;
}

int samp_lookup(const char *name, const sampler **out)
{
    *out = samp_find(name);
    if (*out)
        return HX_OK;
    char list[512] = "";
    size_t len = 0;
    for (int k = 0; samp_registry[k] && len + 1 < sizeof list; k++)
        len += (size_t) snprintf(list + len, sizeof list - len, "%s%s", k ? " " : "", samp_registry[k]->name);
    HX_ERROR(HX_EINVAL, "unknown sampler '%s'; valid: %s", name, list);
}

void samp_defaults(const sampler *sm, samp_opts *o)
{
    hx_param_defaults(sm->params, sm->nparam, o->p);
}

int samp_spec_parse(const char *text, const sampler **sm, samp_opts *o)
{
    char name[64];
    const char *paren = strchr(text, '(');
    size_t n = paren ? (size_t) (paren - text) : strlen(text);
    if (n == 0 || n >= sizeof name)
        HX_ERROR(HX_EINVAL, "sampler '%s' is not NAME or NAME(key=value,...)", text);
    memcpy(name, text, n);
    name[n] = '\0';
    if (samp_lookup(name, sm))
        return HX_EINVAL;
    samp_defaults(*sm, o);
    if (!paren)
        return HX_OK;
    size_t len = strlen(paren);
    if (len < 2 || paren[len - 1] != ')')
        HX_ERROR(HX_EINVAL, "sampler '%s': missing ')'", text);
    char args[512];
    if (len - 2 >= sizeof args)
        HX_ERROR(HX_EINVAL, "sampler '%s': parameter list too long", text);
    memcpy(args, paren + 1, len - 2);
    args[len - 2] = '\0';
    char owner[96];
    snprintf(owner, sizeof owner, "sampler %s", name);
    return hx_param_apply(owner, (*sm)->params, (*sm)->nparam, args, o->p);
}

/* ---- noise ---------------------------------------------------------------------- */

static const char *const noise_names[] = {"none", "normal", "tangent", "iso", NULL};

int samp_noise_parse(const char *name, int *kind)
{
    for (int k = 0; noise_names[k]; k++)
        if (strcmp(noise_names[k], name) == 0) {
            *kind = k;
            return HX_OK;
        }
    HX_ERROR(HX_EINVAL, "unknown noise '%s'; valid: none normal tangent iso", name);
}

const char *samp_noise_name(int kind)
{
    return kind >= 0 && kind <= SAMP_NOISE_ISO ? noise_names[kind] : "?";
}

int samp_apply_noise(const surface *s, const double *par, const samp_noise *noise, double h,
                     unsigned long seed, mesh *m)
{
    if (!noise || noise->kind == SAMP_NOISE_NONE || noise->sigma == 0.0)
        return HX_OK;
    if (!m->uv)
        HX_ERROR(HX_EINVAL, "noise needs the parameter point of every vertex");
    int per = noise->kind == SAMP_NOISE_NORMAL ? 1 : noise->kind == SAMP_NOISE_TANGENT ? 2 : 3;
    double sd = noise->sigma * pow(h, noise->power);
    if (!isfinite(sd))
        HX_ERROR(HX_EINVAL, "noise sigma h^power = %g * %g^%g is not finite", noise->sigma, h, noise->power);
    double *g = hx_alloc(m->nv * (size_t) per, sizeof *g, "noise");
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_taus2);
    if (!g || !rng) {
        free(g);
        if (rng)
            gsl_rng_free(rng);
        HX_ERROR(HX_ENOMEM, "out of memory drawing noise");
    }
    gsl_rng_set(rng, seed);
    for (size_t k = 0; k < m->nv * (size_t) per; k++)   /* vertex order, one stream */
        g[k] = gsl_ran_gaussian(rng, sd);
    gsl_rng_free(rng);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < (long) m->nv; i++) {
        double *x = m->x + 3 * i, *gi = g + (size_t) per * i;
        if (per == 3) {
            for (int c = 0; c < 3; c++)
                x[c] += gi[c];
            continue;
        }
        surf_point p;
        s->eval(par, m->uv[2 * i], m->uv[2 * i + 1], &p);
        /* A tangent frame from the normal alone (orthogonal to round-off): t1 from
         * the coordinate axis least aligned with n, t2 = n x t1.                 */
        const double *n = p.n;
        int a = fabs(n[0]) <= fabs(n[1]) && fabs(n[0]) <= fabs(n[2]) ? 0 : fabs(n[1]) <= fabs(n[2]) ? 1 : 2;
        double e[3] = {0, 0, 0}, t1[3], t2[3];
        e[a] = 1.0;
        t1[0] = n[1] * e[2] - n[2] * e[1];
        t1[1] = n[2] * e[0] - n[0] * e[2];
        t1[2] = n[0] * e[1] - n[1] * e[0];
        double l = sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
        for (int c = 0; c < 3; c++)
            t1[c] /= l;
        t2[0] = n[1] * t1[2] - n[2] * t1[1];
        t2[1] = n[2] * t1[0] - n[0] * t1[2];
        t2[2] = n[0] * t1[1] - n[1] * t1[0];
        for (int c = 0; c < 3; c++)
            x[c] += per == 1 ? gi[0] * n[c] : gi[0] * t1[c] + gi[1] * t2[c];
    }
    free(g);
    return HX_OK;
}

/* ---- helpers for samplers ------------------------------------------------------- */

double samp_wrap(double x, double a, double L)
{
    double y = a + fmod(fmod(x - a, L) + L, L);
    return y >= a + L ? a : y;   /* fmod of a tiny negative number can round to L */
}

void samp_eval_positions(const surface *s, const double *par, mesh *m)
{
    if (s->position) {
#pragma omp parallel for schedule(static)
        for (long i = 0; i < (long) m->nv; i++)
            s->position(par, m->uv[2 * i], m->uv[2 * i + 1], m->x + 3 * i);
        return;
    }
#pragma omp parallel for schedule(static)
    for (long i = 0; i < (long) m->nv; i++) {
        surf_point p;
        s->eval(par, m->uv[2 * i], m->uv[2 * i + 1], &p);
        memcpy(m->x + 3 * i, p.x, sizeof p.x);
    }
}

/* ---- the entry point ------------------------------------------------------------- */

/* Bytes of memory on this machine (0 when unknown). */
static double phys_bytes(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    return pages > 0 && size > 0 ? (double) pages * (double) size : 0.0;
}

int samp_plan(const sampler *sm, const surface *s, const double *par, const samp_opts *o,
              samp_info *info)
{
    memset(info, 0, sizeof *info);
    if (sm->supports && sm->supports(s))
        return HX_EINVAL;
    if (!(o->rho >= 0.0 && o->rho < 0.5))
        HX_ERROR(HX_EINVAL, "perturbation rho = %g is not valid; 0 <= rho < 0.5", o->rho);
    if (o->rho > 0.0 && !sm->rho_ok)
        HX_ERROR(HX_EINVAL, "sampler %s takes no perturbation (rho = %g); rho applies to grid, "
                 "anisotropic and icosphere", sm->name, o->rho);
    if ((o->nu || o->nv) && !sm->counts)
        HX_ERROR(HX_EINVAL, "sampler %s takes h, not an explicit NU x NV grid", sm->name);
    if (o->seed < 1 || o->seed > 4294967295UL)
        HX_ERROR(HX_EINVAL, "seed %lu is not valid; seeds are in [1, 4294967295]", o->seed);
    for (int k = 0; k < sm->nparam; k++) {
        const hx_param *p = &sm->params[k];
        double v = o->p[k];
        int bad = p->type == HX_PARAM_ENUM ? !(v >= 0 && v == floor(v))
                                           : !(v >= p->lo && v <= p->hi) || (p->type == HX_PARAM_INT && v != floor(v));
        if (bad)
            HX_ERROR(HX_EINVAL, "sampler %s: %s = %g is out of range", sm->name, p->name, v);
    }
    if (sm->plan(s, par, o, info))
        return HX_EINVAL;
    if ((double) info->nv > 2147483647.0 || 3.0 * (double) info->nf > 2147483647.0)
        HX_ERROR(HX_EINVAL, "sampler %s: %s (%zu vertices, %zu faces) is beyond 2^31 - 1 indices",
                 sm->name, info->shape, info->nv, info->nf);
    /* A study keeps about 250 bytes per vertex (mesh, rings, truth, one output); the
     * sampler may need more while it runs (Qhull: about 0.7 kB per point).        */
    double need = fmax(250.0 * (double) info->nv, 64.0 * (double) info->nv + info->peak_bytes), have = phys_bytes();
    if (have > 0.0 && need > have)
        HX_ERROR(HX_ENOMEM, "sampler %s: %s (%zu vertices) needs about %.1f GB, more than the %.1f GB "
                 "of this machine", sm->name, info->shape, info->nv, need / 1e9, have / 1e9);
    double area = (s->u1 - s->u0) * (s->v1 - s->v0);
    info->spacing = info->nv ? sqrt(area / (double) info->nv) : 0.0;
    return HX_OK;
}

/* The mesh a sampler made must be the manifold it planned. */
static int check_mesh(const sampler *sm, const mesh *m, const samp_info *info)
{
    size_t nb = 0, bad = 0;
    for (size_t i = 0; i < m->nv; i++) {
        nb += m->vflag[i] == MESH_BOUNDARY;
        bad += (m->vflag[i] & (MESH_NONMANIFOLD | MESH_ISOLATED)) != 0;
    }
    if (bad)
        HX_ERROR(HX_ENUMERIC, "sampler %s: %s has %zu non-manifold or isolated vertices", sm->name,
                 info->shape, bad);
    /* Manifold with boundary loops: E = (3F + B) / 2. */
    long chi = (long) m->nv - (long) (3 * m->nf + nb) / 2 + (long) m->nf;
    if (chi != info->euler)
        HX_ERROR(HX_ENUMERIC, "sampler %s: %s has Euler characteristic %ld, not %d", sm->name,
                 info->shape, chi, info->euler);
    if (info->boundary >= 0 && (long) nb != info->boundary)
        HX_ERROR(HX_ENUMERIC, "sampler %s: %s has %zu boundary vertices, not %ld", sm->name,
                 info->shape, nb, info->boundary);
    return HX_OK;
}

int samp_mesh(const sampler *sm, const surface *s, const double *par, const samp_opts *o,
              const samp_noise *noise, mesh **out, samp_info *info)
{
    *out = NULL;
    samp_info plan, own;
    if (!info)
        info = &own;
    int rc = samp_plan(sm, s, par, o, &plan);
    if (rc)
        return rc;
    mesh *m = NULL;
    if ((rc = sm->sample(s, par, o, &m, info)) != 0)
        return rc;
    info->spacing = plan.spacing;
    if (info->nv != m->nv)
        info->spacing = sqrt((s->u1 - s->u0) * (s->v1 - s->v0) / (double) m->nv);
    info->nv = m->nv;
    info->nf = m->nf;
    if ((rc = samp_apply_noise(s, par, noise, info->h, o->seed, m)) != 0 || (rc = mesh_need_rings(m)) != 0 ||
        (rc = check_mesh(sm, m, info)) != 0) {
        mesh_free(m);
        return rc;
    }
    *out = m;
    return HX_OK;
}

int samp_grid_mesh(const surface *s, const double *par, const samp_opts *o, mesh **out, samp_info *info)
{
    samp_info tmp;
    return samp_mesh(samp_registry[0], s, par, o, NULL, out, info ? info : &tmp);
}
