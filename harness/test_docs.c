/* test_docs.c: the documentation in docs/ against the code (test group "docs").
 *
 * The catalogues are the copies built into the binary (scripts/docs.mk:
 * docs_methods_md, docs_surfaces_md, docs_references_bib), which are also checked to
 * equal the files in docs/ (the tests run from the top of the tree).
 *   - every registered estimator (est_registry) has a section "## NAME" in
 *     docs/methods.md, every registered surface (surf_registry) one in
 *     docs/surfaces.md, in the order of their list.h; every "## " section names a
 *     registered estimator, resp. surface (no stale or duplicate sections);
 *   - each estimator section has the lines "Kind: K." with K = est_kind_name of its
 *     kind, "Formula:", "Support:", "Normal: yes" or "Normal: no" as the estimator
 *     declares needs_normal, "Order:" and "Reference:"; each surface section has
 *     "Formula:", "Domain:", "Parameters:" naming every parameter with its default
 *     ("NAME = %g") or "none", "Normal:", "Curvature:" and "Reference:";
 *   - every "Reference:" line is "[key], [key], ..." and each key is an entry of
 *     docs/references.bib, which has no key twice;
 *   - docs/metrics.md names every column of run_columns (`name`), and
 *     docs/studies.md has a section "## NAME.exp: ..." for every study file in
 *     experiments/;
 *   - harness describe: without a name it lists every registered name; with a
 *     registered name it prints exactly that section; an unknown name fails with
 *     status 1 and "describe: unknown name 'X'; did you mean Y?", Y the nearest
 *     registered name; usage errors give 2.                                      */
#include "../estimators/estimator.h"
#include "../surfaces/surface.h"
#include "cli.h"
#include "cmds.h"
#include "hx.h"
#include "hxtest.h"
#include "run.h"

#include <glob.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void test_docs(void);

extern const char docs_methods_md[];
extern const char docs_surfaces_md[];
extern const char docs_references_bib[];

#define ARGC(a) ((int) (sizeof(a) / sizeof(a[0])))

/* ---- helpers ---------------------------------------------------------------------- */

/* The whole file (malloc'd, NUL-terminated), or NULL. */
static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    char *buf = NULL;
    long size = fseek(fp, 0, SEEK_END) == 0 ? ftell(fp) : -1;
    if (size >= 0 && fseek(fp, 0, SEEK_SET) == 0 && (buf = malloc((size_t) size + 1))) {
        size_t n = fread(buf, 1, (size_t) size, fp);
        buf[n] = '\0';
    }
    fclose(fp);
    return buf;
}

/* One check: a pass, or one FAIL line with the message fmt (two %s: a, b). */
static void expect_at(const char *file, int line, int ok, const char *what, const char *fmt, const char *a,
                      const char *b)
{
    if (ok) {
        hxt_report(1, file, line, what, 0.0, 0.0);
        return;
    }
    char msg[700];
    snprintf(msg, sizeof msg, fmt, a, b);
    hxt_fail_msg(file, line, msg);
}
#define EXPECT(ok, fmt, a, b) expect_at(__FILE__, __LINE__, (ok), #ok, (fmt), (a), (b))

/* The text of the section "## name" of doc, from the heading line to the last
 * non-blank character before the next "# " or "## " heading (malloc'd), or NULL.
 * Written independently of cmd_describe.c, which the describe tests compare.      */
static char *section(const char *doc, const char *name)
{
    size_t nl = strlen(name);
    const char *start = NULL, *end = NULL;
    for (const char *p = doc; *p && !end;) {
        const char *eol = strchr(p, '\n');
        int heading = strncmp(p, "# ", 2) == 0 || strncmp(p, "## ", 3) == 0;
        if (start && heading)
            end = p;
        else if (!start && strncmp(p, "## ", 3) == 0 && strncmp(p + 3, name, nl) == 0 &&
                 (p[3 + nl] == '\n' || p[3 + nl] == '\0'))
            start = p;
        p = eol ? eol + 1 : p + strlen(p);
    }
    if (!start)
        return NULL;
    if (!end)
        end = start + strlen(start);
    while (end > start && (end[-1] == '\n' || end[-1] == ' ' || end[-1] == '\t'))
        end--;
    size_t len = (size_t) (end - start);
    char *s = malloc(len + 1);
    HX_ASSERT(s != NULL);
    memcpy(s, start, len);
    s[len] = '\0';
    return s;
}

/* The line of sec that starts with prefix (pointer to just after it), or NULL. */
static const char *field(const char *sec, const char *prefix)
{
    size_t pl = strlen(prefix);
    for (const char *p = sec; *p;) {
        if (strncmp(p, prefix, pl) == 0)
            return p + pl;
        const char *eol = strchr(p, '\n');
        if (!eol)
            break;
        p = eol + 1;
    }
    return NULL;
}

/* Is key an entry of the .bib text ("@type{key," at the start of a line)? */
static int bib_has(const char *bib, const char *key)
{
    size_t kl = strlen(key);
    for (const char *p = bib; (p = strchr(p, '@'));) {
        int line_start = p == bib || p[-1] == '\n';
        const char *brace = strchr(p, '{');
        p++;
        if (!line_start || !brace)
            continue;
        const char *k = brace + 1;
        if (strncmp(k, key, kl) == 0 && k[kl] == ',')
            return 1;
    }
    return 0;
}

/* Check the "Reference:" line of section sec (of name in file). */
static void check_reference(const char *sec, const char *file, const char *name)
{
    const char *r = field(sec, "Reference: ");
    EXPECT(r != NULL, "%s: section '## %s' has no line 'Reference: [key], ...'", file, name);
    if (!r)
        return;
    int nkeys = 0;
    for (const char *p = r; *p && *p != '\n';) {
        const char *close = *p == '[' ? strchr(p, ']') : NULL;
        const char *eol = strchr(p, '\n');
        int well_formed = close && !(eol && close > eol) && close > p + 1 && close - p < 60;
        if (well_formed) {
            p = close + 1;
            if (strncmp(p, ", ", 2) == 0)
                p += 2;
            else if (*p && *p != '\n')
                well_formed = 0;
        }
        if (!well_formed) {
            EXPECT(0, "%s: section '## %s': the Reference line is not '[key], [key], ...'", file, name);
            return;
        }
        nkeys++;
    }
    /* The keys, now that the line is known to be well formed. */
    for (const char *p = r; *p == '[';) {
        const char *close = strchr(p, ']');
        char key[64], where[200];
        snprintf(key, sizeof key, "%.*s", (int) (close - p - 1), p + 1);
        snprintf(where, sizeof where, "section '## %s' of %s", name, file);
        EXPECT(bib_has(docs_references_bib, key), "docs/references.bib has no entry '%s' (cited in %s)", key,
               where);
        p = close + 1;
        if (strncmp(p, ", ", 2) == 0)
            p += 2;
    }
    EXPECT(nkeys > 0, "%s: section '## %s': the Reference line names no key", file, name);
}

/* ---- the catalogues against the registries ------------------------------------------ */

/* Every "## " heading of doc must be a name of names[0..n-1] (in that order, once). */
static void check_headings(const char *doc, const char *file, const char *const *names, int n)
{
    int last = -1;
    for (const char *p = doc; *p;) {
        const char *eol = strchr(p, '\n');
        size_t l = eol ? (size_t) (eol - p) : strlen(p);
        if (strncmp(p, "## ", 3) == 0) {
            char h[128];
            snprintf(h, sizeof h, "%.*s", (int) (l - 3), p + 3);
            int k = 0;
            while (k < n && strcmp(names[k], h) != 0)
                k++;
            EXPECT(k < n, "%s: section '## %s' names nothing registered (a stale section?)", file, h);
            if (k < n) {
                EXPECT(k > last, "%s: section '## %s' is out of the order of list.h, or repeated", file, h);
                last = k;
            }
        }
        p = eol ? eol + 1 : p + l;
    }
}

static void test_embedded(void)
{
    static const struct {
        const char *path, *text;
    } files[] = {{"docs/methods.md", docs_methods_md},
                 {"docs/surfaces.md", docs_surfaces_md},
                 {"docs/references.bib", docs_references_bib}};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char *disk = slurp(files[i].path);
        EXPECT(disk != NULL, "cannot read %s%s (the tests run from the top of the tree)", files[i].path, "");
        if (disk)
            EXPECT(strcmp(disk, files[i].text) == 0, "the copy of %s built into bin/test is out of date%s",
                   files[i].path, "");
        free(disk);
    }
}

static void test_methods(void)
{
    const char *names[256] = {0};
    int n = 0;
    for (const estimator *const *e = est_registry; *e && n < 256; e++)
        names[n++] = (*e)->name;
    check_headings(docs_methods_md, "docs/methods.md", names, n);
    for (const estimator *const *ep = est_registry; *ep; ep++) {
        const estimator *e = *ep;
        char *sec = section(docs_methods_md, e->name);
        EXPECT(sec != NULL, "docs/methods.md has no section '## %s' for the registered estimator %s", e->name,
               e->name);
        if (!sec)
            continue;
        char want[64];
        snprintf(want, sizeof want, "Kind: %s.", est_kind_name(e->kind));
        EXPECT(field(sec, want) != NULL, "docs/methods.md, section '## %s': no line starting '%s'", e->name, want);
        const char *normal = e->needs_normal ? "Normal: yes" : "Normal: no";
        EXPECT(field(sec, normal) != NULL,
               "docs/methods.md, section '## %s': no line starting '%s' (as needs_normal says)", e->name, normal);
        static const char *const fields[] = {"Formula:", "Support:", "Order:"};
        for (size_t f = 0; f < sizeof fields / sizeof fields[0]; f++)
            EXPECT(field(sec, fields[f]) != NULL, "docs/methods.md, section '## %s': no line starting '%s'",
                   e->name, fields[f]);
        check_reference(sec, "docs/methods.md", e->name);
        free(sec);
    }
}

static void test_surfaces_doc(void)
{
    const char *names[256] = {0};
    int n = 0;
    for (const surface *const *s = surf_registry; *s && n < 256; s++)
        names[n++] = (*s)->name;
    check_headings(docs_surfaces_md, "docs/surfaces.md", names, n);
    for (const surface *const *sp = surf_registry; *sp; sp++) {
        const surface *s = *sp;
        char *sec = section(docs_surfaces_md, s->name);
        EXPECT(sec != NULL, "docs/surfaces.md has no section '## %s' for the registered surface %s", s->name,
               s->name);
        if (!sec)
            continue;
        static const char *const fields[] = {"Formula:", "Domain:", "Normal:", "Curvature:"};
        for (size_t f = 0; f < sizeof fields / sizeof fields[0]; f++)
            EXPECT(field(sec, fields[f]) != NULL, "docs/surfaces.md, section '## %s': no line starting '%s'",
                   s->name, fields[f]);
        /* The parameters line names each parameter with its default. */
        const char *par = field(sec, "Parameters: ");
        EXPECT(par != NULL, "docs/surfaces.md, section '## %s': no line starting '%s'", s->name, "Parameters: ");
        if (par && s->npar == 0)
            EXPECT(strncmp(par, "none", 4) == 0,
                   "docs/surfaces.md, section '## %s': %s has no parameters, want 'Parameters: none'", s->name,
                   s->name);
        for (int k = 0; par && k < s->npar; k++) {
            /* The paragraph of the Parameters line (up to a blank line). */
            const char *stop = strstr(par, "\n\n");
            char want[96], para[1024];
            snprintf(want, sizeof want, "%s = %g", s->par_names[k], s->par_default[k]);
            snprintf(para, sizeof para, "%.*s", (int) (stop ? (size_t) (stop - par) : strlen(par)), par);
            EXPECT(strstr(para, want) != NULL,
                   "docs/surfaces.md, section '## %s': the Parameters line lacks '%s' (the default)", s->name, want);
        }
        check_reference(sec, "docs/surfaces.md", s->name);
        free(sec);
    }
}

/* No key of the .bib is defined twice. */
static void test_bib(void)
{
    const char *bib = docs_references_bib;
    int entries = 0;
    for (const char *p = bib; (p = strchr(p, '@'));) {
        int line_start = p == bib || p[-1] == '\n';
        const char *brace = strchr(p, '{'), *comma = brace ? strchr(brace, ',') : NULL;
        p++;
        if (!line_start || !comma || comma - brace > 64)
            continue;
        char key[72];
        snprintf(key, sizeof key, "%.*s", (int) (comma - brace - 1), brace + 1);
        entries++;
        int dup = 0;
        for (const char *q = comma; (q = strchr(q, '\n'));) {
            q++;
            const char *b2 = *q == '@' ? strchr(q, '{') : NULL;
            size_t kl = strlen(key);
            dup |= b2 && strncmp(b2 + 1, key, kl) == 0 && b2[1 + kl] == ',';
        }
        EXPECT(!dup, "docs/references.bib defines the key '%s' twice%s", key, "");
    }
    EXPECT(entries > 0, "docs/references.bib has no entries%s%s", "", "");
}

/* Every column of the result tables is documented. */
static void test_metrics_doc(void)
{
    char *text = slurp("docs/metrics.md");
    EXPECT(text != NULL, "cannot read %s%s", "docs/metrics.md", "");
    if (!text)
        return;
    for (const run_column *c = run_columns; c->name; c++) {
        char want[80];
        snprintf(want, sizeof want, "`%s`", c->name);
        EXPECT(strstr(text, want) != NULL, "docs/metrics.md does not document the table column %s%s", want, "");
    }
    free(text);
}

/* Every study file has a section in docs/studies.md ("## NAME.exp: ..."). */
static void test_studies_doc(void)
{
    char *text = slurp("docs/studies.md");
    EXPECT(text != NULL, "cannot read %s%s", "docs/studies.md", "");
    glob_t g;
    int found = text && glob("experiments/*.exp", 0, NULL, &g) == 0;
    EXPECT(found, "no experiments/*.exp found%s%s (the tests run from the top of the tree)", "", "");
    for (size_t i = 0; found && i < g.gl_pathc; i++) {
        char want[300];
        snprintf(want, sizeof want, "\n## %s:", g.gl_pathv[i] + strlen("experiments/"));
        EXPECT(strstr(text, want) != NULL, "docs/studies.md has no section '## %s ...' for %s", want + 4,
               g.gl_pathv[i]);
    }
    if (found)
        globfree(&g);
    free(text);
}

/* ---- harness describe ------------------------------------------------------------------ */

/* Run cmd_describe (via cli_main when whole) with stdout captured into *out
 * (malloc'd) and error messages silenced; returns the exit status.               */
static int describe(int argc, char **argv, int whole, char **out)
{
    char path[] = "/tmp/hx-describe-XXXXXX";
    int fd = mkstemp(path);
    HX_ASSERT(fd >= 0);
    fflush(stdout);
    int saved = dup(1);
    HX_ASSERT(saved >= 0);
    dup2(fd, 1);
    close(fd);
    int quiet = hx_set_quiet(1);
    int rc = whole ? cli_main(argc, argv) : cmd_describe(argc, argv);
    hx_set_quiet(quiet);
    fflush(stdout);
    dup2(saved, 1);
    close(saved);
    *out = slurp(path);
    HX_ASSERT(*out != NULL);
    remove(path);
    return rc;
}

static void check_describe_name(const char *name, const char *doc, const char *file)
{
    char *want = section(doc, name), *got = NULL;
    char *av[] = {"describe", (char *) name};
    int rc = describe(ARGC(av), av, 0, &got);
    EXPECT(rc == 0, "harness describe %s failed: %s", name, hx_last_error());
    size_t wl = want ? strlen(want) : 0;
    EXPECT(want && strncmp(got, want, wl) == 0 && got[wl] == '\n' && got[wl + 1] == '\0',
           "harness describe %s does not print its section of %s", name, file);
    free(want);
    free(got);
}

static void test_describe(void)
{
    char *out;
    /* Without a name: every registered name is listed. */
    char *none[] = {"describe"};
    CHECK(describe(ARGC(none), none, 0, &out) == 0);
    for (const estimator *const *e = est_registry; *e; e++) {
        char w[80];
        snprintf(w, sizeof w, "\n  %s ", (*e)->name);
        EXPECT(strstr(out, w) != NULL, "harness describe does not list the estimator %s%s", (*e)->name, "");
    }
    for (const surface *const *s = surf_registry; *s; s++) {
        char w[80];
        snprintf(w, sizeof w, "\n  %s ", (*s)->name);
        EXPECT(strstr(out, w) != NULL, "harness describe does not list the surface %s%s", (*s)->name, "");
    }
    free(out);

    /* Every registered name: exactly its section. */
    for (const estimator *const *e = est_registry; *e; e++)
        check_describe_name((*e)->name, docs_methods_md, "docs/methods.md");
    for (const surface *const *s = surf_registry; *s; s++)
        check_describe_name((*s)->name, docs_surfaces_md, "docs/surfaces.md");

    /* Through the command table. */
    char *whole[] = {"harness", "describe", "tangent"};
    CHECK(describe(ARGC(whole), whole, 1, &out) == 0);
    CHECK(strncmp(out, "## tangent\n", 11) == 0);
    free(out);

    /* Unknown names: status 1, nothing on stdout, one line naming the nearest name. */
    static const struct {
        const char *name, *want;
    } typos[] = {{"tangnet", "tangent"},   {"torsu", "torus"},       {"Enneper", "enneper"},
                 {"jet4", "jet"},          {"normal_maxx", "normal_max"}, {"stable-gauss", "stable_gauss"},
                 {"cotan_voronio", "cotan_voronoi"}};
    for (size_t k = 0; k < sizeof typos / sizeof typos[0]; k++) {
        char *av[] = {"describe", (char *) typos[k].name};
        int rc = describe(ARGC(av), av, 0, &out);
        CHECK(rc == 1);
        CHECK(out[0] == '\0');
        free(out);
        char want[200];
        snprintf(want, sizeof want, "describe: unknown name '%s'; did you mean %s?", typos[k].name, typos[k].want);
        EXPECT(strcmp(hx_last_error(), want) == 0, "describe: got the message '%s', want '%s'", hx_last_error(),
               want);
    }
    char *typo_whole[] = {"harness", "describe", "tangnet"};
    CHECK(describe(ARGC(typo_whole), typo_whole, 1, &out) == 1);
    free(out);

    /* Usage: --help 0; two names or an unknown option 2. */
    char *help[] = {"describe", "--help"};
    CHECK(describe(ARGC(help), help, 0, &out) == 0);
    CHECK(strncmp(out, "usage: harness describe", 23) == 0);
    free(out);
    char *two[] = {"describe", "tangent", "torus"};
    CHECK(describe(ARGC(two), two, 0, &out) == 2);
    free(out);
    char *opt[] = {"describe", "--bogus"};
    CHECK(describe(ARGC(opt), opt, 0, &out) == 2);
    free(out);
}

void test_docs(void)
{
    test_embedded();
    test_methods();
    test_surfaces_doc();
    test_bib();
    test_metrics_doc();
    test_studies_doc();
    test_describe();
}
