/* out.c: output files written to a temporary, checked, synced and renamed (out.h).
 *
 * Every stream is a stdio cookie stream over a file descriptor (fopencookie), so the
 * first errno of a failed write is kept with the stream and the message can name
 * the reason, however late the buffered write fails.  A commit is
 *   1. fflush, fsync (temporaries), close every stream of the group: any error ->
 *      remove every temporary, report, replace nothing;
 *   2. a journal FIRST.commit.HOST.PID when the group has two or more temporaries
 *      (written and synced, with its directory);
 *   3. the renames, with SIGINT, SIGTERM, SIGHUP and SIGPIPE blocked, so that only
 *      an uncatchable signal or a crash can fall between two renames;
 *   4. fsync of every directory that got a rename, then the journal is removed.
 * The registry of temporaries (fixed slots of NUL-terminated paths, published
 * with a signal fence before the slot is marked used) is what the signal handler
 * and the atexit handler unlink.                                                 */
#define _GNU_SOURCE /* fopencookie */
#include "out.h"

#include "hx.h"
#include "num.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- registry of temporaries, signals, atexit ----------------------------------- */

/* Copy src into dst[cap], truncating; append "sep src" to a list (both no-ops past the end). */
static void copy_str(char *dst, size_t cap, const char *src)
{
    size_t n = strlen(src);
    if (n >= cap)
        n = cap - 1;
    memcpy(dst, src, n);
    dst[n] = '\0';
}

static void list_add(char *list, size_t cap, const char *item)
{
    size_t len = strlen(list);   /* < cap: copy_str truncates, so cap - len >= 1 */
    if (len)
        copy_str(list + len, cap - len, ", ");
    len = strlen(list);
    copy_str(list + len, cap - len, item);
}

#define OUT_SLOTS 32

static struct {
    volatile sig_atomic_t used;
    char tmp[OUT_PATH_MAX + 160];
    char target[OUT_PATH_MAX];
    char shown[512];        /* the path as given, for messages */
} reg[OUT_SLOTS];

static const int out_signals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};
#define NSIG_OUT ((int) (sizeof out_signals / sizeof out_signals[0]))
static struct sigaction sa_default;
static char host[128];
static long kill_after = -1, lines_out;
static int kill_sig = SIGTERM, kill_at;   /* kill_at: 1 commit, 2 rename */

/* Test hook HX_TEST_FAULT=SITE[:N] (hx.h): the N-th call (every call without N) of
 * one system call site fails with EIO, so that tests reach the error paths a
 * healthy file system never takes.  Sites here: alloc (the stream's memory,
 * counted with every other allocation), fsync (of a temporary), close, journal
 * (creating the commit journal), journal_write, journal_sync, rename, fsync_dir. */

/* Remove every registered temporary (async-signal-safe: unlink only). */
static void unlink_all(void)
{
    for (int i = 0; i < OUT_SLOTS; i++)
        if (reg[i].used)
            unlink(reg[i].tmp);
}

static void on_signal(int sig)
{
    int saved = errno;
    unlink_all();
    sigaction(sig, &sa_default, NULL);
    raise(sig);   /* SA_NODEFER: delivered now, with the default action */
    errno = saved;
}

static void on_exit_cleanup(void)
{
    char list[1024] = "";
    int n = 0;
    for (int i = 0; i < OUT_SLOTS; i++)
        if (reg[i].used && n++ < 4)
            list_add(list, sizeof list, reg[i].shown);
    unlink_all();
    for (int i = 0; i < OUT_SLOTS; i++)
        reg[i].used = 0;
    int q = hx_set_quiet(1);
    hx_set_quiet(q);
    if (n && !q)
        fprintf(stderr, "harness: the process exited before %s%s %s complete; the temporar%s "
                "removed and the previous file%s left unchanged\n", list, n > 4 ? ", ..." : "",
                n > 1 ? "were" : "was", n > 1 ? "ies were" : "y was", n > 1 ? "s" : "");
}

static void sanitize_host(void)
{
    /* gethostname writes at most sizeof h - 1 bytes (truncating a long name, which
     * is fine here) or nothing, so h stays terminated; an empty name is localhost. */
    char h[sizeof host] = "";
    (void) gethostname(h, sizeof h - 1);
    snprintf(host, sizeof host, "%s", h[0] ? h : "localhost");
    for (char *c = host; *c; c++)
        if (strchr("/ \t\n", *c))   /* *c != '\0': never the terminator */
            *c = '_';
}

static void read_hooks(void)
{
    const char *a = getenv("HX_TEST_KILL_AFTER"), *at = getenv("HX_TEST_KILL_AT"),
               *sg = getenv("HX_TEST_KILL_SIGNAL");
    long v;
    kill_after = a && num_long_q(a, 1, 1L << 40, &v) == 0 ? v : -1;
    lines_out *= kill_after >= 0;   /* the count restarts once the hook is unset (tests) */
    kill_at = !at ? 0 : strcmp(at, "commit") == 0 ? 1 : strcmp(at, "rename") == 0 ? 2 : 0;
    kill_sig = !sg ? SIGTERM : strcmp(sg, "INT") == 0 ? SIGINT : strcmp(sg, "HUP") == 0 ? SIGHUP
             : strcmp(sg, "KILL") == 0 ? SIGKILL : SIGTERM;
}

static void out_init(void)
{
    static int done;
    if (done)
        return;
    done = 1;
    sanitize_host();
    memset(&sa_default, 0, sizeof sa_default);
    sa_default.sa_handler = SIG_DFL;
    sigemptyset(&sa_default.sa_mask);
    for (int k = 0; k < NSIG_OUT; k++) {
        struct sigaction old, sa;
        (void) sigaction(out_signals[k], NULL, &old);   /* cannot fail for these signals */
        if (old.sa_handler == SIG_IGN)
            continue;   /* nohup and friends: stay ignored */
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_NODEFER;
        sigaction(out_signals[k], &sa, NULL);
    }
    atexit(on_exit_cleanup);
}

static void hook(int at)
{
    if (kill_at == at)
        raise(kill_sig);
}

static int slot_take(const char *tmp, const char *target, const char *shown)
{
    for (int i = 0; i < OUT_SLOTS; i++)
        if (!reg[i].used) {
            copy_str(reg[i].tmp, sizeof reg[i].tmp, tmp);
            copy_str(reg[i].target, sizeof reg[i].target, target);
            copy_str(reg[i].shown, sizeof reg[i].shown, shown);
            atomic_signal_fence(memory_order_seq_cst);
            reg[i].used = 1;
            return i;
        }
    return -1;
}

/* i: the slot of an OUT_TEMP output (always taken). */
static void slot_release(int i) { reg[i].used = 0; }

/* ---- cookie streams --------------------------------------------------------------- */

typedef struct {
    int fd;
    int own;      /* close fd with the stream */
    int err;      /* first errno */
} out_ck;

/* The reason of a stream error: the first errno of a failed write (every failed
 * write records one; EIO only as a guard against printing "Success").          */
static int ck_errno(const out_ck *k) { return k->err ? k->err : EIO; }

static ssize_t ck_write1(out_ck *k, const char *buf, size_t n)
{
    size_t done = 0;
    while (done < n) {
        ssize_t w = write(k->fd, buf + done, n - done);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0) {
            if (!k->err)
                k->err = w < 0 ? errno : EIO;
            return (ssize_t) done;
        }
        done += (size_t) w;
    }
    return (ssize_t) done;
}

static ssize_t ck_write(void *c, const char *buf, size_t n)
{
    out_ck *k = c;
    if (kill_after < 0)
        return ck_write1(k, buf, n);
    /* Test hook: stop right after the kill_after-th line. */
    size_t done = 0;
    while (done < n) {
        const char *nl = memchr(buf + done, '\n', n - done);
        size_t part = nl ? (size_t) (nl - (buf + done)) + 1 : n - done;
        ssize_t w = ck_write1(k, buf + done, part);
        done += w > 0 ? (size_t) w : 0;
        if (w < (ssize_t) part)
            return (ssize_t) done;
        if (nl && ++lines_out == kill_after)
            raise(kill_sig);
    }
    return (ssize_t) done;
}

static int ck_close(void *c)
{
    out_ck *k = c;
    if (k->own) {
        int bad = close(k->fd) != 0;
        if (hx_fault("close"))
            bad = 1;
        if (bad && !k->err)
            k->err = errno;
    }
    k->fd = -1;
    return k->err ? -1 : 0;
}

/* A stream over fd; NULL (fd closed when own) when out of memory. */
static FILE *ck_open(int fd, int own, int line_buffered, out_ck **ckp)
{
    out_ck *k = hx_fault("alloc") ? NULL : calloc(1, sizeof *k);
    cookie_io_functions_t io = {NULL, ck_write, NULL, ck_close};
    FILE *fp = k ? fopencookie(k, "w", io) : NULL;
    if (!fp) {
        free(k);
        if (own)
            close(fd);
        return NULL;
    }
    k->fd = fd;
    k->own = own;
    setvbuf(fp, NULL, line_buffered || kill_after >= 0 ? _IOLBF : _IOFBF, (size_t) 1 << 16);
    *ckp = k;
    return fp;
}

/* ---- paths ------------------------------------------------------------------------ */

static const char *shown(const out_file *o)
{
    return o->kind == OUT_STDOUT ? "standard output" : o->path;
}

/* dir (without a trailing slash, "." for none) and base of path. */
static void split_path(const char *path, char *dir, size_t dcap, const char **base)
{
    const char *sl = strrchr(path, '/');
    if (!sl) {
        snprintf(dir, dcap, ".");
        *base = path;
    } else if (sl == path) {
        snprintf(dir, dcap, "/");
        *base = sl + 1;
    } else {
        snprintf(dir, dcap, "%.*s", (int) (sl - path), path);
        *base = sl + 1;
    }
}

/* Follow symbolic links of the last component (relative targets are relative to
 * the link's directory), then make the directory absolute when it exists.
 * 0, or an errno (ELOOP, ENAMETOOLONG).                                          */
static int canon(const char *path, char *out, size_t cap)
{
    char cur[OUT_PATH_MAX], link[OUT_PATH_MAX], dir[OUT_PATH_MAX];
    const char *base;
    if (strlen(path) >= sizeof cur)
        return ENAMETOOLONG;
    snprintf(cur, sizeof cur, "%s", path);
    for (int hops = 0;; hops++) {
        struct stat st;
        if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode))
            break;
        if (hops == 40)
            return ELOOP;
        ssize_t n = readlink(cur, link, sizeof link - 1);
        if (n < 0)
            break;
        link[n] = '\0';
        split_path(cur, dir, sizeof dir, &base);
        if (link[0] == '/' || strcmp(dir, ".") == 0) {
            snprintf(cur, sizeof cur, "%s", link);
        } else if ((size_t) snprintf(cur, sizeof cur, "%s/%s", dir, link) >= sizeof cur) {
            return ENAMETOOLONG;
        }
    }
    split_path(cur, dir, sizeof dir, &base);
    char real[PATH_MAX];
    const char *d = realpath(dir, real) ? real : dir;
    if ((size_t) snprintf(out, cap, "%s%s%s", d, strcmp(d, "/") == 0 ? "" : "/", base) >= cap)
        return ENAMETOOLONG;
    return 0;
}

static int fsync_dir(const char *dir)
{
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0)
        return errno;
    int e = (hx_fault("fsync_dir") ? -1 : fsync(fd)) != 0 ? errno : 0;   /* the hook stands in for fsync */
    close(fd);
    return e == EINVAL || e == ENOTSUP || e == EROFS ? 0 : e;
}

/* ---- stale temporaries ------------------------------------------------------------ */

/* The PID of a name "...<sep>HOST.PID" (sep ".tmp." or ".commit."), else 0. */
static long stale_pid(const char *name, const char *sep)
{
    const char *dot = strrchr(name, '.');
    if (!dot || !dot[1])
        return 0;
    for (const char *c = dot + 1; *c; c++)
        if (*c < '0' || *c > '9')
            return 0;
    size_t hl = strlen(host), sl = strlen(sep);
    if ((size_t) (dot - name) < sl + hl || strncmp(dot - hl, host, hl) != 0 ||
        strncmp(dot - hl - sl, sep, sl) != 0)
        return 0;
    long pid;
    if (num_long_q(dot + 1, 1, 1L << 30, &pid))
        return 0;
    if (pid == (long) getpid() || !(kill((pid_t) pid, 0) == -1 && errno == ESRCH))
        return 0;
    return pid;
}

/* A journal of a dead process: report a mixed state, remove its temporaries. */
static void sweep_journal(const char *jpath, long pid)
{
    char buf[16384], replaced[1024] = "", kept[1024] = "";
    int fd = open(jpath, O_RDONLY | O_CLOEXEC);
    ssize_t n = fd >= 0 ? read(fd, buf, sizeof buf - 1) : -1;
    if (fd >= 0)
        close(fd);
    buf[n > 0 ? n : 0] = '\0';
    char suffix[200];
    snprintf(suffix, sizeof suffix, ".tmp.%s.%ld", host, pid);
    int nrep = 0, nkept = 0;
    for (char *save = NULL, *l = strtok_r(buf, "\n", &save); l; l = strtok_r(NULL, "\n", &save)) {
        char *tab = strchr(l, '\t');
        if (!tab)
            continue;
        *tab = '\0';
        const char *tmp = tab + 1;
        size_t tl = strlen(tmp), sl = strlen(suffix);
        int ours = tl > sl && strcmp(tmp + tl - sl, suffix) == 0;
        char *list = access(tmp, F_OK) == 0 ? kept : replaced;
        if (list == kept)
            nkept++;
        else
            nrep++;
        list_add(list, 1024, l);
        if (ours && list == kept)
            unlink(tmp);
    }
    if (nrep && nkept)
        HX_REPORT(HX_OK, "warning: process %ld on %s was killed while committing its outputs, "
                  "leaving a mixed state: replaced %s; not replaced (previous version kept) %s; "
                  "rerun that command", pid, host, replaced, kept);
    unlink(jpath);
}

void out_sweep(const char *path)
{
    out_init();
    char c[OUT_PATH_MAX], dir[OUT_PATH_MAX], p[2 * OUT_PATH_MAX];
    const char *base;
    if (canon(path, c, sizeof c))
        return;
    split_path(c, dir, sizeof dir, &base);
    DIR *d = opendir(dir);
    if (!d)
        return;
    /* Journals first: they read which temporaries are still there. */
    for (int pass = 0; pass < 2; pass++) {
        rewinddir(d);
        for (struct dirent *e; (e = readdir(d));) {
            long pid = stale_pid(e->d_name, pass ? ".tmp." : ".commit.");
            if (!pid)
                continue;
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            if (pass == 0)
                sweep_journal(p, pid);
            else
                unlink(p);
        }
    }
    closedir(d);
}

/* ---- open ------------------------------------------------------------------------- */

/* Another open output of this process with the same target: its index, else -1. */
static int open_twice(const char *target)
{
    for (int i = 0; i < OUT_SLOTS; i++)
        if (reg[i].used && strcmp(reg[i].target, target) == 0)
            return i;
    return -1;
}

static int open_stdout(out_file *o)
{
    fflush(stdout);
    out_ck *k;
    o->fp = ck_open(STDOUT_FILENO, 0, isatty(STDOUT_FILENO), &k);
    if (!o->fp)
        HX_ERROR(HX_ENOMEM, "out of memory opening standard output");
    o->kind = OUT_STDOUT;   /* set once open: a failed out_open leaves OUT_NONE */
    o->ck = k;
    return HX_OK;
}

static int open_direct(out_file *o)
{
    int fd = open(o->target, O_WRONLY | O_TRUNC | O_NOCTTY | O_CLOEXEC);
    if (fd < 0)
        HX_ERROR(HX_EIO, "cannot write %s: %s", o->path, strerror(errno));
    out_ck *k;
    o->fp = ck_open(fd, 1, 0, &k);
    if (!o->fp)
        HX_ERROR(HX_ENOMEM, "out of memory opening %s", o->path);
    o->kind = OUT_DIRECT;
    o->ck = k;
    return HX_OK;
}

/* The temporary next to the target, with the mode and owner of the file it replaces. */
static int open_temp(out_file *o, const struct stat *old)
{
    /* target < OUT_PATH_MAX, host < 128 and the PID < 21 characters: no truncation */
    snprintf(o->tmp, sizeof o->tmp, "%s.tmp.%s.%ld", o->target, host, (long) getpid());
    int other = open_twice(o->target);
    if (other >= 0)
        HX_ERROR(HX_EINVAL, "cannot write %s: it is already being written as another output "
                 "of this command (%s)", o->path, reg[other].shown);
    o->slot = slot_take(o->tmp, o->target, o->path);
    if (o->slot < 0)
        HX_ERROR(HX_EIO, "cannot write %s: more than %d outputs open at once", o->path, OUT_SLOTS);
    int fd = open(o->tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0 && errno == EEXIST && unlink(o->tmp) == 0)   /* our own PID: a reused one */
        fd = open(o->tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0) {
        int e = errno;
        slot_release(o->slot);
        o->slot = -1;
        HX_ERROR(HX_EIO, "cannot write %s: %s (creating the temporary %s)", o->path, strerror(e),
                 o->tmp);
    }
    if (old) {
        (void) fchmod(fd, old->st_mode & 07777);
        if (old->st_uid != geteuid() || old->st_gid != getegid())
            if (fchown(fd, old->st_uid, old->st_gid) == 0)
                (void) fchmod(fd, old->st_mode & 07777);   /* chown may clear set-id bits */
    }
    out_ck *k;
    o->fp = ck_open(fd, 1, 0, &k);
    if (!o->fp) {
        unlink(o->tmp);
        slot_release(o->slot);
        o->slot = -1;
        HX_ERROR(HX_ENOMEM, "out of memory opening %s", o->path);
    }
    o->kind = OUT_TEMP;
    o->ck = k;
    return HX_OK;
}

int out_open(out_file *o, const char *path)
{
    memset(o, 0, sizeof *o);
    o->slot = -1;
    out_init();
    read_hooks();
    if (strcmp(path, "-") == 0) {
        snprintf(o->path, sizeof o->path, "-");
        return open_stdout(o);
    }
    if (!*path)
        HX_ERROR(HX_EINVAL, "cannot write '': empty file name");
    if (strlen(path) >= sizeof o->path)
        HX_ERROR(HX_EIO, "cannot write %.60s...: path too long", path);
    snprintf(o->path, sizeof o->path, "%s", path);
    int e = canon(path, o->target, sizeof o->target);
    if (e)
        HX_ERROR(HX_EIO, "cannot write %s: %s", path, strerror(e));
    struct stat st;
    int have = stat(o->target, &st) == 0;
    /* A target that exists and is not a regular file (/dev/null, a pipe) is written
     * directly: renaming a temporary onto it would replace the device.           */
    if (have && !S_ISREG(st.st_mode))
        return open_direct(o);
    out_sweep(o->target);
    return open_temp(o, have ? &st : NULL);
}

/* ---- commit ----------------------------------------------------------------------- */

/* fp is set exactly while the output is open (kind != OUT_NONE). */
static int is_open(const out_file *o)
{
    return o && o->fp;
}

/* Step 1 for one output: 0, or the errno of its first failure. */
static int finish_stream(out_file *o)
{
    out_ck *k = o->ck;
    int e = 0;
    if (fflush(o->fp) != 0 || ferror(o->fp))
        e = ck_errno(k);
    if (!e && o->kind == OUT_TEMP && (hx_fault("fsync") ? -1 : fsync(k->fd)) != 0)
        e = errno;
    if (fclose(o->fp) != 0 && !e)
        e = ck_errno(k);
    o->fp = NULL;
    free(k);
    o->ck = NULL;
    return e;
}

static void drop_temp(out_file *o)
{
    if (o->kind == OUT_TEMP) {
        unlink(o->tmp);
        slot_release(o->slot);
        o->slot = -1;
    }
    o->kind = OUT_NONE;
}

/* Step 2: the journal (path in jp), synced with its directory.  0 or an errno. */
static int write_journal(out_file *const *os, int n, const out_file *first, char *jp, size_t cap)
{
    char dir[OUT_PATH_MAX];
    const char *base;
    snprintf(jp, cap, "%s.commit.%s.%ld", first->target, host, (long) getpid());
    int fd = hx_fault("journal") ? -1 : open(jp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0)
        return errno;
    int e = 0;
    for (int i = 0; i < n && !e; i++) {
        if (!os[i] || os[i]->kind != OUT_TEMP)
            continue;
        char line[2 * OUT_PATH_MAX + 100];
        int len = snprintf(line, sizeof line, "%s\t%s\n", os[i]->target, os[i]->tmp);
        if ((hx_fault("journal_write") ? -1 : write(fd, line, (size_t) len)) != len)
            e = errno ? errno : EIO;
    }
    if (!e && (hx_fault("journal_sync") ? -1 : fsync(fd)) != 0)
        e = errno;
    int ce = close(fd) != 0 ? errno : 0;
    if (!e)
        e = ce;
    split_path(jp, dir, sizeof dir, &base);
    if (!e)
        e = fsync_dir(dir);
    if (e)
        unlink(jp);
    return e;
}

/* Step 3: rename every temporary (the caller blocks the catchable signals). */
static int rename_all(out_file *const *os, int n)
{
    int rc = HX_OK, done = 0;
    char renamed[1024] = "";
    for (int i = 0; i < n; i++) {
        out_file *o = os[i];
        if (!o || o->kind != OUT_TEMP)
            continue;
        if (rc == HX_OK && (hx_fault("rename") ? -1 : rename(o->tmp, o->target)) != 0) {
            int e = errno;
            HX_REPORT(HX_EIO, "cannot replace %s: %s (renaming %s)%s%s", o->path, strerror(e),
                      o->tmp, done ? "; already replaced: " : "", renamed);
            rc = HX_EIO;
        }
        if (rc) {
            drop_temp(o);
            continue;
        }
        slot_release(o->slot);
        o->slot = -1;
        if (done++ < 8)
            list_add(renamed, sizeof renamed, o->path);
        if (done == 1)
            hook(2);
    }
    return rc;
}

/* Step 4: make the renames durable (each directory once). */
static int sync_dirs(out_file *const *os, int n)
{
    for (int i = 0; i < n; i++) {
        out_file *o = os[i];
        if (!o || o->kind != OUT_TEMP)
            continue;
        char dir[OUT_PATH_MAX];
        const char *base;
        split_path(o->target, dir, sizeof dir, &base);
        int seen = 0;
        for (int j = 0; j < i && !seen; j++)
            if (os[j] && os[j]->kind == OUT_TEMP) {
                char dj[OUT_PATH_MAX];
                const char *bj;
                split_path(os[j]->target, dj, sizeof dj, &bj);
                seen = strcmp(dj, dir) == 0;
            }
        int e = seen ? 0 : fsync_dir(dir);
        if (e)
            HX_ERROR(HX_EIO, "cannot sync directory %s: %s (%s was replaced but may not survive "
                     "a crash)", dir, strerror(e), o->path);
    }
    return HX_OK;
}

int out_commit_all(out_file *const *os, int n)
{
    int first_bad = -1, err = 0, ntemp = 0;
    const out_file *first = NULL;
    for (int i = 0; i < n; i++) {
        if (!is_open(os[i]))
            continue;
        int e = finish_stream(os[i]);
        if (e && first_bad < 0) {
            first_bad = i;
            err = e;
        }
        if (os[i]->kind == OUT_TEMP && !ntemp++)
            first = os[i];
    }
    if (first_bad >= 0) {
        HX_REPORT(HX_EIO, "cannot write %s: %s%s", shown(os[first_bad]), strerror(err),
                  ntemp ? "; no output was replaced" : "");
        for (int i = 0; i < n; i++)
            if (os[i])
                drop_temp(os[i]);
        return HX_EIO;
    }
    hook(1);
    /* Steps 2 to 4 with SIGINT, SIGTERM, SIGHUP, SIGPIPE held: a signal arriving
     * now is delivered after the last rename, the syncs and the journal's removal. */
    sigset_t block, old;
    sigemptyset(&block);
    for (int k = 0; k < NSIG_OUT; k++)
        sigaddset(&block, out_signals[k]);
    sigprocmask(SIG_BLOCK, &block, &old);
    char jp[OUT_PATH_MAX + 200] = "";
    int e = ntemp >= 2 ? write_journal(os, n, first, jp, sizeof jp) : 0;
    if (e) {
        HX_REPORT(HX_EIO, "cannot write %s: %s (writing the commit journal); no output was "
                  "replaced", first->path, strerror(e));
        for (int i = 0; i < n; i++)
            if (os[i])
                drop_temp(os[i]);
        sigprocmask(SIG_SETMASK, &old, NULL);
        return HX_EIO;
    }
    int rc = rename_all(os, n);
    if (rc == HX_OK)
        rc = sync_dirs(os, n);
    if (jp[0])
        unlink(jp);
    for (int i = 0; i < n; i++)
        if (os[i] && os[i]->kind != OUT_NONE)
            os[i]->kind = OUT_NONE;
    sigprocmask(SIG_SETMASK, &old, NULL);
    return rc;
}

int out_commit(out_file *o)
{
    return out_commit_all(&o, 1);
}

void out_abort(out_file *o)
{
    if (!is_open(o))   /* a zeroed, committed or aborted output */
        return;
    fclose(o->fp);
    o->fp = NULL;
    free(o->ck);
    o->ck = NULL;
    drop_temp(o);
}

void out_abort_all(out_file *const *os, int n)
{
    for (int i = 0; i < n; i++)
        out_abort(os[i]);
}

/* ---- checks ----------------------------------------------------------------------- */

int out_same_file(const char *a, const char *b)
{
    if (strcmp(a, "-") == 0 || strcmp(b, "-") == 0)
        return 0;
    struct stat sa, sb;
    int ha = stat(a, &sa) == 0, hb = stat(b, &sb) == 0;
    if (ha && hb)
        return S_ISREG(sa.st_mode) && S_ISREG(sb.st_mode) && sa.st_dev == sb.st_dev &&
               sa.st_ino == sb.st_ino;
    if (ha != hb)
        return 0;
    char ca[OUT_PATH_MAX], cb[OUT_PATH_MAX];
    return canon(a, ca, sizeof ca) == 0 && canon(b, cb, sizeof cb) == 0 && strcmp(ca, cb) == 0;
}

int out_refuse_input(const char *cmd, const char *out_what, const char *out_path,
                     const char *in_what, const char *in_path)
{
    struct stat so, si;
    if (strcmp(out_path, "-") == 0 || stat(out_path, &so) != 0 || stat(in_path, &si) != 0)
        return HX_OK;
    if (!S_ISREG(so.st_mode) || so.st_dev != si.st_dev || so.st_ino != si.st_ino)
        return HX_OK;
    HX_ERROR(HX_EINVAL, "%s: %s %s is the same file as %s %s; refusing to overwrite an input",
             cmd, out_what, out_path, in_what, in_path);
}

int out_stdout_check(const char *cmd)
{
    int e = 0;
    errno = 0;
    if (fflush(stdout) != 0)
        e = errno;
    if (!ferror(stdout))
        return HX_OK;
    clearerr(stdout);
    HX_ERROR(HX_EIO, "%s: cannot write standard output: %s", cmd, e ? strerror(e) : "write error");
}
