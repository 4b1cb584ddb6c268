/* test_out.c: output files (out.h): never lost, never partial, never silent.
 *
 * A commit replaces the file with the complete new content, keeps its mode, writes
 * through a symbolic link (which stays a link), and leaves no temporary; a write
 * error (/dev/full, standard output on /dev/full) is one line naming the file and
 * the reason, and replaces nothing, also in a group (out_commit_all) where only
 * one output fails; one target given twice, or an output that is an input, is
 * refused; stale temporaries of dead processes on this host are swept and those
 * of live processes or other hosts are not; a journal left by a process killed
 * between two renames is reported as a mixed state; SIGTERM and an exit() from a
 * library remove the temporaries; the test hooks raise signals where they say.
 * Processes that must die run in fork()ed children.  Files live in a mkdtemp
 * directory.                                                                    */
#include "hx.h"
#include "hxtest.h"
#include "out.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char tdir[64];

static const char *tp(char *buf, const char *name)
{
    snprintf(buf, 512, "%s/%s", tdir, name);
    return buf;
}

static void put(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    HX_ASSERT(fp);
    fputs(text, fp);
    HX_ASSERT(fclose(fp) == 0);
}

/* 1 when the file holds exactly text. */
static int holds(const char *path, const char *text)
{
    char buf[4096];
    FILE *fp = fopen(path, "r");
    if (!fp)
        return 0;
    size_t n = fread(buf, 1, sizeof buf - 1, fp);
    fclose(fp);
    buf[n] = '\0';
    return strcmp(buf, text) == 0;
}

/* Entries of the directory whose name contains part. */
static int count_named(const char *part)
{
    DIR *d = opendir(tdir);
    HX_ASSERT(d);
    int n = 0;
    for (struct dirent *e; (e = readdir(d));)
        n += strstr(e->d_name, part) != NULL;
    closedir(d);
    return n;
}

static const char *host_name(void)
{
    static char h[128];
    if (gethostname(h, sizeof h - 1) != 0 || !h[0])
        snprintf(h, sizeof h, "localhost");
    for (char *c = h; *c; c++)
        if (*c == '/' || *c == ' ')
            *c = '_';
    return h;
}

/* A PID that is certainly not alive: a child that has exited and been reaped. */
static long dead_pid(void)
{
    pid_t p = fork();
    HX_ASSERT(p >= 0);
    if (p == 0)
        _exit(0);
    HX_ASSERT(waitpid(p, NULL, 0) == p);
    return (long) p;
}

/* Run fn in a child; its wait status. */
static int in_child(void (*fn)(void))
{
    fflush(stdout);
    fflush(stderr);
    pid_t p = fork();
    HX_ASSERT(p >= 0);
    if (p == 0) {
        hx_set_quiet(1);
        fn();
        _exit(0);
    }
    int st;
    HX_ASSERT(waitpid(p, &st, 0) == p);
    return st;
}

static void test_commit(void)
{
    char a[512], link[512];
    out_file o;
    /* New file, then a replacement that keeps mode 0640. */
    tp(a, "a.txt");
    CHECK(out_open(&o, a) == HX_OK);
    fputs("one\n", o.fp);
    CHECK(count_named(".tmp.") == 1);
    CHECK(out_commit(&o) == HX_OK);
    CHECK(holds(a, "one\n"));
    CHECK(count_named(".tmp.") == 0);
    HX_ASSERT(chmod(a, 0640) == 0);
    CHECK(out_open(&o, a) == HX_OK);
    fputs("two\n", o.fp);
    CHECK(out_commit(&o) == HX_OK);
    struct stat st;
    CHECK(stat(a, &st) == 0 && (st.st_mode & 07777) == 0640);
    CHECK(holds(a, "two\n"));

    /* Through a symbolic link: the target is replaced, the link stays. */
    tp(link, "link.txt");
    HX_ASSERT(symlink("a.txt", link) == 0);
    CHECK(out_open(&o, link) == HX_OK);
    fputs("three\n", o.fp);
    CHECK(out_commit(&o) == HX_OK);
    CHECK(lstat(link, &st) == 0 && S_ISLNK(st.st_mode));
    CHECK(holds(a, "three\n"));
    CHECK(stat(a, &st) == 0 && (st.st_mode & 07777) == 0640);
    CHECK(count_named(".tmp.") == 0);

    /* An aborted output leaves the file as it was. */
    CHECK(out_open(&o, a) == HX_OK);
    fputs("partial", o.fp);
    out_abort(&o);
    out_abort(&o);   /* idempotent */
    CHECK(holds(a, "three\n"));
    CHECK(count_named(".tmp.") == 0);

    /* The temporary is named PATH.tmp.HOST.PID. */
    char want[700];
    snprintf(want, sizeof want, "a.txt.tmp.%s.%ld", host_name(), (long) getpid());
    CHECK(out_open(&o, a) == HX_OK);
    CHECK(count_named(want) == 1);
    out_abort(&o);
    remove(link);
}

static void test_errors(void)
{
    char a[512], b[512];
    out_file o, p;
    tp(a, "keep.txt");
    tp(b, "keep2.txt");
    put(a, "old a\n");
    put(b, "old b\n");

    /* /dev/full: one line naming the file and the reason. */
    CHECK(out_open(&o, "/dev/full") == HX_OK);
    for (int i = 0; i < 10000; i++)
        fputs("row\n", o.fp);
    CHECK(out_commit(&o) == HX_EIO);
    CHECK(strstr(hx_last_error(), "/dev/full") && strstr(hx_last_error(), strerror(ENOSPC)));

    /* A group where one output fails replaces nothing. */
    CHECK(out_open(&o, a) == HX_OK && out_open(&p, "/dev/full") == HX_OK);
    fputs("new a\n", o.fp);
    fputs("new b\n", p.fp);
    out_file *g[2] = {&o, &p};
    CHECK(out_commit_all(g, 2) == HX_EIO);
    CHECK(strstr(hx_last_error(), "/dev/full") && strstr(hx_last_error(), "no output was replaced"));
    CHECK(holds(a, "old a\n"));
    CHECK(count_named(".tmp.") == 0);

    /* A group that succeeds replaces both, and removes its journal. */
    CHECK(out_open(&o, a) == HX_OK && out_open(&p, b) == HX_OK);
    fputs("new a\n", o.fp);
    fputs("new b\n", p.fp);
    CHECK(out_commit_all(g, 2) == HX_OK);
    CHECK(holds(a, "new a\n") && holds(b, "new b\n"));
    CHECK(count_named(".tmp.") == 0 && count_named(".commit.") == 0);

    /* The same target twice (also through another spelling): refused. */
    char other[512];
    snprintf(other, sizeof other, "%s/./keep.txt", tdir);
    CHECK(out_open(&o, a) == HX_OK);
    CHECK(out_open(&p, other) != HX_OK);
    CHECK(strstr(hx_last_error(), "already being written"));
    out_abort(&o);
    CHECK(count_named(".tmp.") == 0);

    /* Standard output on /dev/full: "standard output" and the reason. */
    fflush(stdout);
    int saved = dup(1), full = open("/dev/full", O_WRONLY);
    HX_ASSERT(saved >= 0 && full >= 0);
    dup2(full, 1);
    close(full);
    int rc1 = out_open(&o, "-");
    fputs("rows\n", o.fp);
    int rc2 = out_commit(&o);
    printf("help text\n");
    int rc3 = out_stdout_check("list");
    char msg[512];
    snprintf(msg, sizeof msg, "%s", hx_last_error());
    dup2(saved, 1);
    close(saved);
    CHECK(rc1 == HX_OK && rc2 == HX_EIO && rc3 == HX_EIO);
    CHECK(strstr(msg, "list: cannot write standard output") && strstr(msg, strerror(ENOSPC)));
    CHECK(out_stdout_check("list") == HX_OK);

    /* A missing directory: named. */
    tp(other, "no/such/dir/x.tsv");
    CHECK(out_open(&o, other) == HX_EIO && strstr(hx_last_error(), other));
}

static void test_same_file(void)
{
    char a[512], b[512], l[512], h[512], n1[512], n2[512];
    tp(a, "s1.txt");
    tp(b, "s2.txt");
    tp(l, "s1.link");
    tp(h, "s1.hard");
    put(a, "x");
    put(b, "y");
    HX_ASSERT(symlink("s1.txt", l) == 0 && link(a, h) == 0);
    CHECK(out_same_file(a, a));
    CHECK(out_same_file(a, l));
    CHECK(out_same_file(a, h));
    CHECK(!out_same_file(a, b) && !out_same_file(a, "/proc/self/stat"));
    CHECK(!out_same_file("-", "-"));
    CHECK(!out_same_file("/dev/null", "/dev/null"));
    tp(n1, "new.txt");
    snprintf(n2, sizeof n2, "%s/../%s/new.txt", tdir, strrchr(tdir, '/') + 1);
    CHECK(out_same_file(n1, n2));     /* neither exists yet */
    CHECK(out_refuse_input("run", "-o", l, "the experiment file", a) == HX_EINVAL);
    CHECK(strstr(hx_last_error(), l) && strstr(hx_last_error(), a) &&
          strstr(hx_last_error(), "refusing to overwrite an input"));
    CHECK(out_refuse_input("run", "-o", b, "the experiment file", a) == HX_OK);
    CHECK(out_refuse_input("run", "-o", n1, "the experiment file", a) == HX_OK);
    remove(l);
    remove(h);
    remove(b);
}

static void test_sweep(void)
{
    char a[512], t[700];
    const char *host = host_name();
    tp(a, "sw.txt");
    put(a, "old\n");
    long dead = dead_pid();
    /* Stale (dead PID, this host), live (our parent), another host's. */
    snprintf(t, sizeof t, "%s.tmp.%s.%ld", a, host, dead);
    put(t, "stale");
    snprintf(t, sizeof t, "%s/other.tsv.tmp.%s.%ld", tdir, host, dead);
    put(t, "stale too");
    snprintf(t, sizeof t, "%s.tmp.%s.%ld", a, host, (long) getppid());
    put(t, "live");
    snprintf(t, sizeof t, "%s.tmp.%s-elsewhere.%ld", a, host, dead);
    put(t, "other host");
    out_file o;
    CHECK(out_open(&o, a) == HX_OK);
    out_abort(&o);
    snprintf(t, sizeof t, ".tmp.%s.%ld", host, dead);
    CHECK(count_named(t) == 0);
    snprintf(t, sizeof t, ".tmp.%s.%ld", host, (long) getppid());
    CHECK(count_named(t) == 1);
    snprintf(t, sizeof t, ".tmp.%s-elsewhere.", host);
    CHECK(count_named(t) == 1);
    CHECK(holds(a, "old\n"));

    /* A journal of a process killed between renames: reported, temporaries removed. */
    char b[512], tb[700], j[700];
    tp(b, "sw2.txt");
    put(b, "old b\n");
    snprintf(tb, sizeof tb, "%s.tmp.%s.%ld", b, host, dead);
    put(tb, "new b, never renamed");
    snprintf(j, sizeof j, "%s.commit.%s.%ld", a, host, dead);
    char jt[4000];
    snprintf(jt, sizeof jt, "%s\t%s.tmp.%s.%ld\n%s\t%s\n", a, a, host, dead, b, tb);
    put(j, jt);
    hx_set_quiet(1);
    CHECK(out_open(&o, a) == HX_OK);
    CHECK(strstr(hx_last_error(), "mixed state") && strstr(hx_last_error(), "replaced") &&
          strstr(hx_last_error(), "sw2.txt"));
    out_abort(&o);
    CHECK(count_named(".commit.") == 0);
    snprintf(t, sizeof t, ".tmp.%s.%ld", host, dead);
    CHECK(count_named(t) == 0);
    CHECK(holds(b, "old b\n"));
    /* Leave only the live process's and the other host's files, then remove them. */
    DIR *d = opendir(tdir);
    for (struct dirent *e; d && (e = readdir(d));)
        if (strstr(e->d_name, ".tmp."))
            remove(tp(t, e->d_name));
    if (d)
        closedir(d);
    remove(b);
}

/* Children: an output interrupted by SIGTERM, by exit(), by the hooks. */
static void child_term(void)
{
    char a[512];
    out_file o;
    if (out_open(&o, tp(a, "sig.txt")))
        _exit(3);
    fputs("partial\n", o.fp);
    fflush(o.fp);
    raise(SIGTERM);
    _exit(4);
}

static void child_exit(void)
{
    char a[512];
    out_file o;
    if (out_open(&o, tp(a, "sig.txt")))
        _exit(3);
    fputs("partial\n", o.fp);
    exit(1);   /* as libgomp's gomp_fatal does */
}

static void child_hook_rows(void)
{
    char a[512];
    out_file o;
    setenv("HX_TEST_KILL_AFTER", "2", 1);
    if (out_open(&o, tp(a, "sig.txt")))
        _exit(3);
    for (int i = 0; i < 100; i++)
        fprintf(o.fp, "row %d\n", i);
    out_commit(&o);
    _exit(4);
}

static void child_hook_rename(void)
{
    char a[512], b[512];
    out_file o, p;
    setenv("HX_TEST_KILL_AT", "rename", 1);
    setenv("HX_TEST_KILL_SIGNAL", "KILL", 1);
    if (out_open(&o, tp(a, "sig.txt")) || out_open(&p, tp(b, "sig2.txt")))
        _exit(3);
    fputs("new\n", o.fp);
    fputs("new 2\n", p.fp);
    out_file *g[2] = {&o, &p};
    out_commit_all(g, 2);
    _exit(4);
}

static void child_hook_rename_term(void)
{
    char a[512], b[512];
    out_file o, p;
    setenv("HX_TEST_KILL_AT", "rename", 1);
    if (out_open(&o, tp(a, "sig.txt")) || out_open(&p, tp(b, "sig2.txt")))
        _exit(3);
    fputs("term\n", o.fp);
    fputs("term 2\n", p.fp);
    out_file *g[2] = {&o, &p};
    out_commit_all(g, 2);
    _exit(4);
}

static void test_signals(void)
{
    char a[512], b[512];
    tp(a, "sig.txt");
    tp(b, "sig2.txt");
    put(a, "old\n");
    put(b, "old 2\n");
    int st = in_child(child_term);
    CHECK(WIFSIGNALED(st) && WTERMSIG(st) == SIGTERM);
    CHECK(holds(a, "old\n") && count_named(".tmp.") == 0);
    st = in_child(child_exit);
    CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 1);
    CHECK(holds(a, "old\n") && count_named(".tmp.") == 0);
    st = in_child(child_hook_rows);
    CHECK(WIFSIGNALED(st) && WTERMSIG(st) == SIGTERM);
    CHECK(holds(a, "old\n") && count_named(".tmp.") == 0);

    /* SIGKILL between the two renames: the first is replaced, the second not, the
     * journal says so and the next out_open reports the mixed state.              */
    st = in_child(child_hook_rename);
    CHECK(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL);
    CHECK(holds(a, "new\n") && holds(b, "old 2\n"));
    CHECK(count_named(".commit.") == 1 && count_named(".tmp.") == 1);
    out_file o;
    CHECK(out_open(&o, a) == HX_OK);
    CHECK(strstr(hx_last_error(), "mixed state") && strstr(hx_last_error(), "sig2.txt"));
    out_abort(&o);
    CHECK(count_named(".commit.") == 0 && count_named(".tmp.") == 0);

    /* SIGTERM between renames is held until both are done: all new, then death. */
    st = in_child(child_hook_rename_term);
    CHECK(WIFSIGNALED(st) && WTERMSIG(st) == SIGTERM);
    CHECK(holds(a, "term\n") && holds(b, "term 2\n"));
    CHECK(count_named(".commit.") == 0 && count_named(".tmp.") == 0);
    remove(a);
    remove(b);
}

/* The error paths a healthy file system never takes, through HX_TEST_FAULT (out.h),
 * and the limits: every failure one line naming the file and the reason, nothing
 * replaced (or, for a directory sync after the renames, said to be replaced), no
 * temporary and no journal left.                                                */
static int fault_commit(const char *site, const char *a, const char *b, int group)
{
    out_file o, p;
    hx_fault_set(site);
    int rc = out_open(&o, a);
    if (rc == HX_OK && group)
        rc = out_open(&p, b);
    if (rc) {
        hx_fault_set(NULL);
        return -1;
    }
    fputs("new\n", o.fp);
    if (group)
        fputs("new 2\n", p.fp);
    out_file *g[2] = {&o, &p};
    rc = out_commit_all(g, group ? 2 : 1);
    hx_fault_set(NULL);
    return rc;
}

static void test_fault_sites(void)
{
    char a[512], b[512], c[512];
    tp(a, "f1.txt");
    tp(b, "f2.txt");
    put(a, "old\n");
    put(b, "old 2\n");
    const char *eio = strerror(EIO);

    /* Memory for the stream: a temporary, a device, standard output. */
    out_file o;
    hx_fault_set("alloc");
    CHECK(out_open(&o, a) == HX_ENOMEM && strstr(hx_last_error(), "out of memory opening") &&
          strstr(hx_last_error(), a));
    CHECK(out_open(&o, "/dev/null") == HX_ENOMEM && strstr(hx_last_error(), "/dev/null"));
    CHECK(out_open(&o, "-") == HX_ENOMEM && strstr(hx_last_error(), "standard output"));
    hx_fault_set(NULL);
    CHECK(count_named(".tmp.") == 0);

    /* fsync or close of a temporary: nothing replaced, alone or in a group. */
    static const char *const early[] = {"fsync", "close"};
    for (int k = 0; k < 2; k++)
        for (int group = 0; group < 2; group++) {
            CHECK(fault_commit(early[k], a, b, group) == HX_EIO);
            CHECK(strstr(hx_last_error(), "cannot write") && strstr(hx_last_error(), a) &&
                  strstr(hx_last_error(), eio) && strstr(hx_last_error(), "no output was replaced"));
            CHECK(holds(a, "old\n") && holds(b, "old 2\n"));
            CHECK(count_named(".tmp.") == 0 && count_named(".commit.") == 0);
        }
    /* The commit journal cannot be created, or its directory not synced. */
    static const char *const journal[] = {"journal", "fsync_dir:1", "journal_write", "journal_sync"};
    for (int k = 0; k < 4; k++) {
        CHECK(fault_commit(journal[k], a, b, 1) == HX_EIO);
        CHECK(strstr(hx_last_error(), "writing the commit journal") && strstr(hx_last_error(), eio) &&
              strstr(hx_last_error(), "no output was replaced"));
        CHECK(holds(a, "old\n") && holds(b, "old 2\n"));
        CHECK(count_named(".tmp.") == 0 && count_named(".commit.") == 0);
    }
    /* The first rename fails: nothing replaced.  The second: the first is named. */
    CHECK(fault_commit("rename", a, b, 0) == HX_EIO);
    CHECK(strstr(hx_last_error(), "cannot replace") && strstr(hx_last_error(), a) && !strstr(hx_last_error(), "already"));
    CHECK(holds(a, "old\n") && count_named(".tmp.") == 0);
    CHECK(fault_commit("rename:2", a, b, 1) == HX_EIO);
    CHECK(strstr(hx_last_error(), "cannot replace") && strstr(hx_last_error(), b) &&
          strstr(hx_last_error(), "already replaced: ") && strstr(hx_last_error(), a));
    CHECK(holds(a, "new\n") && holds(b, "old 2\n"));
    CHECK(count_named(".tmp.") == 0 && count_named(".commit.") == 0);
    put(a, "old\n");
    /* The directory sync after the renames: replaced, but said not to be durable. */
    CHECK(fault_commit("fsync_dir", a, b, 0) == HX_EIO);
    CHECK(strstr(hx_last_error(), "cannot sync directory") && strstr(hx_last_error(), "was replaced but may not survive"));
    CHECK(holds(a, "new\n") && count_named(".tmp.") == 0);
    put(a, "old\n");
    /* Two outputs in one directory: synced once (the second sync would fail). */
    CHECK(fault_commit("fsync_dir:3", a, b, 1) == HX_OK);
    CHECK(holds(a, "new\n") && holds(b, "new 2\n"));
    /* A malformed hook is ignored. */
    CHECK(fault_commit("rename:x", a, b, 0) == HX_OK);
    CHECK(fault_commit("averyveryverylongsite", a, b, 0) == HX_OK);
    CHECK(fault_commit(":3", a, b, 0) == HX_OK);
    CHECK(count_named(".tmp.") == 0 && count_named(".commit.") == 0);

    /* Limits: 32 outputs at once, an empty name, a path too long, a link loop. */
    static out_file many[33];
    int opened = 0;
    for (int i = 0; i < 33; i++) {
        char n[64];
        snprintf(n, sizeof n, "many%d.txt", i);
        if (out_open(&many[i], tp(c, n)) == HX_OK)
            opened++;
        else
            CHECK(i == 32 && strstr(hx_last_error(), "more than 32 outputs open at once") &&
                  strstr(hx_last_error(), "many32.txt"));
    }
    CHECK(opened == 32);
    for (int i = 0; i < 33; i++)
        out_abort(&many[i]);
    CHECK(count_named(".tmp.") == 0 && count_named("many") == 0);
    CHECK(out_open(&o, "") == HX_EINVAL && strstr(hx_last_error(), "empty file name"));
    static char longp[OUT_PATH_MAX + 10];
    memset(longp, 'a', sizeof longp - 1);
    CHECK(out_open(&o, longp) == HX_EIO && strstr(hx_last_error(), "path too long"));
    /* Shorter than the limit, but the absolute directory makes it too long. */
    memset(longp, 'a', OUT_PATH_MAX - 10);
    longp[OUT_PATH_MAX - 10] = '\0';
    CHECK(out_open(&o, longp) == HX_EIO && strncmp(hx_last_error(), "cannot write aaaa", 17) == 0);
    char l1[512], l2[512];
    tp(l1, "loop1");
    tp(l2, "loop2");
    HX_ASSERT(symlink("loop2", l1) == 0 && symlink("loop1", l2) == 0);
    CHECK(out_open(&o, l1) == HX_EIO && strstr(hx_last_error(), l1) && strstr(hx_last_error(), strerror(ELOOP)));
    CHECK(!out_same_file(l1, l2));
    remove(l1);
    remove(l2);
    /* A link with a relative target in another directory, and one with an absolute one. */
    char sub[512], ln[512], abs_target[600];
    tp(sub, "sub");
    HX_ASSERT(mkdir(sub, 0755) == 0);
    tp(ln, "sub/rel.link");
    HX_ASSERT(symlink("../f1.txt", ln) == 0);
    CHECK(out_open(&o, ln) == HX_OK);
    fputs("via rel\n", o.fp);
    CHECK(out_commit(&o) == HX_OK && holds(a, "via rel\n"));
    remove(ln);
    snprintf(abs_target, sizeof abs_target, "%s", a);
    HX_ASSERT(symlink(abs_target, ln) == 0);
    CHECK(out_same_file(ln, a) && !out_same_file(ln, b));
    remove(ln);
    CHECK(rmdir(sub) == 0);
    /* One path existing, the other not: never the same file. */
    tp(c, "absent.txt");
    CHECK(!out_same_file(a, c) && !out_same_file(c, a));
    CHECK(out_refuse_input("eval", "-o", "/dev/null", "--mesh", "/dev/null") == HX_OK);
    CHECK(out_refuse_input("eval", "-o", "-", "--mesh", a) == HX_OK);
    /* A file at the root's level: the directory "/" is kept as it is. */
    CHECK(out_same_file("/hx-no-such-file", "//hx-no-such-file"));
    remove(a);
    remove(b);
}

/* Children whose signal is ignored (as under nohup): the hooks raise it, nothing
 * happens, the commit completes and the child exits normally.                    */
static void child_ignored_hooks(void)
{
    char a[512];
    out_file o;
    signal(SIGTERM, SIG_IGN);
    setenv("HX_TEST_KILL_AFTER", "2", 1);
    setenv("HX_TEST_KILL_AT", "commit", 1);
    if (out_open(&o, tp(a, "ign.txt")))
        exit(3);
    for (int i = 0; i < 5; i++)
        fprintf(o.fp, "row %d\n", i);
    fputs("no newline", o.fp);
    exit(out_commit(&o) == HX_OK ? 0 : 4);
}

/* A child that exits with five outputs open: one line naming four and "...". */
static void child_exit_many(void)
{
    char a[512];
    out_file o[5];
    hx_set_quiet(0);
    int fd = open(tp(a, "exit.err"), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0)
        exit(3);
    dup2(fd, 2);
    close(fd);
    for (int i = 0; i < 5; i++) {
        char n[32];
        snprintf(n, sizeof n, "ex%d.txt", i);
        if (out_open(&o[i], tp(a, n)))
            exit(3);
        fputs("partial\n", o[i].fp);
    }
    exit(1);
}

static void test_more(void)
{
    char a[512], b[512], c[700];
    const char *host = host_name();
    out_file o, p;
    tp(a, "m1.txt");
    tp(b, "m2.txt");

    /* Hooks parsed but not firing; every signal name. */
    static const char *const sigs[] = {"INT", "HUP", "KILL", "BOGUS"};
    for (int k = 0; k < 4; k++) {
        setenv("HX_TEST_KILL_SIGNAL", sigs[k], 1);
        setenv("HX_TEST_KILL_AT", "never", 1);
        setenv("HX_TEST_KILL_AFTER", "x", 1);
        CHECK(out_open(&o, a) == HX_OK);
        fputs("a\nb\n", o.fp);
        CHECK(out_commit(&o) == HX_OK && holds(a, "a\nb\n"));
    }
    unsetenv("HX_TEST_KILL_SIGNAL");
    unsetenv("HX_TEST_KILL_AT");
    unsetenv("HX_TEST_KILL_AFTER");

    int st = in_child(child_ignored_hooks);
    CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    CHECK(holds(tp(c, "ign.txt"), "row 0\nrow 1\nrow 2\nrow 3\nrow 4\nno newline"));
    remove(c);
    st = in_child(child_exit_many);
    CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 1);
    FILE *fp = fopen(tp(c, "exit.err"), "r");
    char line[2048] = "";
    if (fp) {
        if (!fgets(line, sizeof line, fp))
            line[0] = '\0';
        fclose(fp);
    }
    CHECK(strstr(line, "the process exited before") && strstr(line, "ex0.txt") && strstr(line, ", ...") &&
          strstr(line, "temporaries were removed"));
    CHECK(count_named(".tmp.") == 0 && count_named("ex") == 1);
    remove(c);

    /* Names the sweep must leave alone: not a PID, no PID, PID too large, our own
     * PID; a journal line without a tab; a journal whose outputs were all replaced
     * (no warning); a journal that cannot be read (a directory). */
    long dead = dead_pid();
    static const char *const keep_fmt[] = {"k1.txt.tmp.%s.12a", "k2.txt.tmp.%s.", "k3.txt.tmp.%s.99999999999",
                                           "k4.txt.tmp.%s.0", "k5.txt.tmp.%s.1-2"};
    for (int k = 0; k < 5; k++) {
        char n[256];
        snprintf(n, sizeof n, keep_fmt[k], host);
        put(tp(c, n), "keep");
    }
    snprintf(c, sizeof c, "%s/x.%s.%ld", tdir, host, dead);
    put(c, "no separator");
    snprintf(c, sizeof c, "%s.tmp.%s.%ld", a, host, (long) getpid());
    put(c, "our own PID: a stale one of a reused PID");
    snprintf(c, sizeof c, "%s.commit.%s.%ld", a, host, dead);
    char jt[2000];
    snprintf(jt, sizeof jt, "no tab here\n%s\t%s.tmp.%s.%ld\n", a, a, host, dead);
    put(c, jt);
    hx_set_quiet(1);
    HX_REPORT(HX_EINVAL, "marker");
    CHECK(out_open(&o, a) == HX_OK);
    CHECK(strcmp(hx_last_error(), "marker") == 0);   /* no warning: nothing mixed */
    CHECK(count_named(".commit.") == 0 && count_named("k1.txt.tmp") == 1 && count_named("k2.txt.tmp") == 1 &&
          count_named("k3.txt.tmp") == 1 && count_named("k4.txt.tmp") == 1 && count_named("k5.txt.tmp") == 1 &&
          count_named("x.") == 1);
    fputs("fresh\n", o.fp);
    CHECK(out_commit(&o) == HX_OK && holds(a, "fresh\n"));
    snprintf(c, sizeof c, "%s.commit.%s.%ld", a, host, dead);
    HX_ASSERT(mkdir(c, 0755) == 0);
    out_sweep(a);
    CHECK(rmdir(c) == 0 || count_named(".commit.") == 0);
    DIR *d = opendir(tdir);
    for (struct dirent *e; d && (e = readdir(d));)
        if (strstr(e->d_name, ".tmp.") || strncmp(e->d_name, "x.", 2) == 0)
            remove(tp(c, e->d_name));
    if (d)
        closedir(d);
    static char lp[OUT_PATH_MAX + 10];
    memset(lp, 'b', sizeof lp - 1);
    out_sweep(lp);                    /* too long: nothing to do */
    CHECK(!out_same_file(lp, lp));

    /* A directory as output; a relative path and a relative link in the current
     * directory; a shown path longer than the registry keeps; NULL and closed
     * entries in a group; ten outputs in two directories. */
    CHECK(out_open(&o, tdir) == HX_EIO && strstr(hx_last_error(), strerror(EISDIR)));
    char cwd[512];
    HX_ASSERT(getcwd(cwd, sizeof cwd));
    HX_ASSERT(chdir(tdir) == 0);
    HX_ASSERT(symlink("m1.txt", "rel.link") == 0);
    CHECK(out_open(&o, "rel.link") == HX_OK);
    fputs("rel\n", o.fp);
    CHECK(out_commit(&o) == HX_OK && holds(a, "rel\n"));
    remove("rel.link");
    HX_ASSERT(chdir(cwd) == 0);
    size_t len = (size_t) snprintf(c, sizeof c, "%s", tdir);
    while (len < 600)
        len += (size_t) snprintf(c + len, sizeof c - len, "/.");
    snprintf(c + len, sizeof c - len, "/m2.txt");
    CHECK(out_open(&o, c) == HX_OK);
    fputs("long\n", o.fp);
    out_file *g3[3] = {NULL, &o, NULL};
    CHECK(out_commit_all(g3, 3) == HX_OK && holds(b, "long\n"));
    CHECK(out_commit_all(g3, 3) == HX_OK);     /* already committed: skipped */
    out_abort(NULL);
    out_abort(&o);
    char sub[512];
    tp(sub, "d2");
    HX_ASSERT(mkdir(sub, 0755) == 0);
    static out_file ten[10];
    out_file *gt[11];
    for (int i = 0; i < 10; i++) {
        char n[64];
        snprintf(n, sizeof n, "%sten%d.txt", i % 2 ? "d2/" : "", i);
        CHECK(out_open(&ten[i], tp(c, n)) == HX_OK);
        fprintf(ten[i].fp, "%d\n", i);
        gt[i] = &ten[i];
    }
    gt[10] = NULL;
    CHECK(out_commit_all(gt, 11) == HX_OK);
    CHECK(holds(tp(c, "ten0.txt"), "0\n") && holds(tp(c, "d2/ten9.txt"), "9\n"));
    for (int i = 0; i < 10; i++) {
        char n[64];
        snprintf(n, sizeof n, "%sten%d.txt", i % 2 ? "d2/" : "", i);
        remove(tp(c, n));
    }
    CHECK(rmdir(sub) == 0);
    /* A failing group with a NULL entry; a close fault after a write error. */
    CHECK(out_open(&o, a) == HX_OK && out_open(&p, "/dev/full") == HX_OK);
    for (int i = 0; i < 20000; i++)
        fputs("row\n", p.fp);
    out_file *gf[3] = {&o, NULL, &p};
    hx_fault_set("close");
    CHECK(out_commit_all(gf, 3) == HX_EIO && strstr(hx_last_error(), "no output was replaced"));
    hx_fault_set(NULL);
    CHECK(holds(a, "rel\n") && count_named(".tmp.") == 0);

    /* Another owner's file (only as root): owner and mode kept. */
    if (geteuid() == 0) {
        HX_ASSERT(chown(a, 65534, 65534) == 0 && chmod(a, 0604) == 0);
        CHECK(out_open(&o, a) == HX_OK);
        fputs("owned\n", o.fp);
        CHECK(out_commit(&o) == HX_OK && holds(a, "owned\n"));
        struct stat sa;
        CHECK(stat(a, &sa) == 0 && sa.st_uid == 65534 && sa.st_gid == 65534 && (sa.st_mode & 07777) == 0604);
    }
    /* Same-file corner cases. */
    CHECK(!out_same_file(a, "-") && !out_same_file(a, "/dev/null") && !out_same_file("/dev/null", a));
    CHECK(out_refuse_input("eval", "-o", "/dev/null", "--mesh", a) == HX_OK);
    CHECK(out_refuse_input("eval", "-o", a, "--mesh", b) == HX_OK);
    CHECK(out_refuse_input("eval", "-o", tp(c, "absent"), "--mesh", a) == HX_OK);
    CHECK(out_refuse_input("eval", "-o", a, "--mesh", tp(c, "absent")) == HX_OK);
    remove(a);
    remove(b);
}

/* ---- branches of out.c reached by nothing else (docs/coverage.md) ------------------- */

/* exit() with one output open, not quiet: the singular message; stdout to /dev/full
 * flushed before out_stdout_check: "write error" (the error is in the flag only). */
static void child_exit_one(void)
{
    char a[512];
    out_file o;
    hx_set_quiet(0);
    int fd = open(tp(a, "exit1.err"), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0)
        exit(3);
    dup2(fd, 2);
    close(fd);
    if (out_open(&o, tp(a, "one.txt")))
        exit(3);
    fputs("partial\n", o.fp);
    exit(1);
}

static void child_stdout_flag(void)
{
    int fd = open("/dev/full", O_WRONLY);
    if (fd < 0 || dup2(fd, 1) < 0)
        exit(3);
    fputs("x", stdout);
    fflush(stdout);   /* fails: the error flag is set, the buffer emptied */
    int rc = out_stdout_check("t");
    exit(rc == HX_EIO && strstr(hx_last_error(), "t: cannot write standard output: write error") ? 0 : 4);
}

static void test_cov_extras(void)
{
    char a[512], b[512], c[700], d[700];
    const char *host = host_name();
    out_file o, p, q;
    tp(a, "x1.txt");
    tp(b, "x2.txt");
    put(a, "old\n");
    put(b, "old 2\n");

    int st = in_child(child_exit_one);
    CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 1);
    FILE *fp = fopen(tp(c, "exit1.err"), "r");
    char line[2048] = "";
    if (fp) {
        if (!fgets(line, sizeof line, fp))
            line[0] = '\0';
        fclose(fp);
    }
    CHECK(strstr(line, "the process exited before") && strstr(line, "one.txt was complete; the temporary was "
                                                                     "removed and the previous file left unchanged"));
    CHECK(count_named("one.txt") == 0);
    remove(c);
    st = in_child(child_stdout_flag);
    CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 0);

    /* The hooks firing with the signal ignored: the commit goes on. */
    struct sigaction ign, old;
    memset(&ign, 0, sizeof ign);
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    HX_ASSERT(sigaction(SIGHUP, &ign, &old) == 0);
    static const char *const at[] = {"commit", "rename"};
    for (int k = 0; k < 2; k++) {
        setenv("HX_TEST_KILL_SIGNAL", "HUP", 1);
        setenv("HX_TEST_KILL_AT", at[k], 1);
        setenv("HX_TEST_KILL_AFTER", "1", 1);
        CHECK(out_open(&o, a) == HX_OK);
        fputs("hup\nhup\n", o.fp);
        CHECK(out_commit(&o) == HX_OK && holds(a, "hup\nhup\n"));
    }
    /* A write error while the line hook counts lines. */
    CHECK(out_open(&o, "/dev/full") == HX_OK);
    fputs("one\ntwo\n", o.fp);
    CHECK(out_commit(&o) == HX_EIO && strstr(hx_last_error(), "/dev/full"));
    unsetenv("HX_TEST_KILL_SIGNAL");
    unsetenv("HX_TEST_KILL_AT");
    unsetenv("HX_TEST_KILL_AFTER");
    HX_ASSERT(sigaction(SIGHUP, &old, NULL) == 0);

    /* A whole buffer's write fails inside fwrite: flushing then has nothing to
     * write and succeeds, the error is in the stream's flag. */
    static char big[1 << 16];
    CHECK(out_open(&o, "/dev/full") == HX_OK);
    CHECK(fwrite(big, 1, sizeof big, o.fp) < sizeof big);
    CHECK(out_commit(&o) == HX_EIO && strstr(hx_last_error(), strerror(ENOSPC)));
    /* A device in a group: written directly, skipped by the journal and the syncs;
     * NULL entries; out_abort_all. */
    put(a, "old\n");
    CHECK(out_open(&o, a) == HX_OK && out_open(&p, "/dev/null") == HX_OK && out_open(&q, b) == HX_OK);
    fputs("g1\n", o.fp), fputs("gn\n", p.fp), fputs("g2\n", q.fp);
    out_file *g[4] = {NULL, &p, &o, &q};   /* entries before the first temporary too */
    CHECK(out_commit_all(g, 4) == HX_OK && holds(a, "g1\n") && holds(b, "g2\n"));
    CHECK(out_open(&o, a) == HX_OK && out_open(&q, b) == HX_OK);
    out_file *g2[3] = {&o, NULL, &q};
    hx_fault_set("journal");
    CHECK(out_commit_all(g2, 3) == HX_EIO && strstr(hx_last_error(), "writing the commit journal"));
    hx_fault_set(NULL);
    /* The first rename fails: the second output is not renamed either. */
    CHECK(out_open(&o, a) == HX_OK && out_open(&q, b) == HX_OK);
    hx_fault_set("rename:1");
    CHECK(out_commit_all(g2, 3) == HX_EIO && strstr(hx_last_error(), "cannot replace"));
    hx_fault_set(NULL);
    CHECK(holds(a, "g1\n") && holds(b, "g2\n") && count_named(".tmp.") == 0 && count_named(".commit.") == 0);
    CHECK(out_open(&o, a) == HX_OK && out_open(&q, b) == HX_OK);
    out_abort_all(g2, 3);
    CHECK(holds(a, "g1\n") && count_named(".tmp.") == 0);

    /* Links: a bare relative name in the working directory; a target too long. */
    char cwd[4096];
    HX_ASSERT(getcwd(cwd, sizeof cwd));
    HX_ASSERT(chdir(tdir) == 0);
    remove("rel_l");
    HX_ASSERT(symlink("rel_t", "rel_l") == 0);
    CHECK(out_open(&o, "rel_l") == HX_OK);
    fputs("rel\n", o.fp);
    CHECK(out_commit(&o) == HX_OK);
    HX_ASSERT(chdir(cwd) == 0);
    CHECK(holds(tp(c, "rel_t"), "rel\n"));
    remove(c);
    remove(tp(c, "rel_l"));
    /* an absolute link target */
    tp(c, "abs_l");
    HX_ASSERT(symlink(tp(d, "abs_t"), c) == 0);
    CHECK(out_open(&o, c) == HX_OK);
    fputs("abs\n", o.fp);
    CHECK(out_commit(&o) == HX_OK && holds(d, "abs\n"));
    remove(c);
    remove(d);
    static char longt[4091];   /* with the directory: more than OUT_PATH_MAX */
    memset(longt, 'l', sizeof longt - 1);
    tp(c, "long_l");
    HX_ASSERT(symlink(longt, c) == 0);
    CHECK(out_open(&o, c) == HX_EIO && strstr(hx_last_error(), strerror(ENAMETOOLONG)));
    remove(c);

    /* The temporary's name is taken by a directory: reported, nothing replaced. */
    snprintf(c, sizeof c, "%s.tmp.%s.%ld", a, host, (long) getpid());
    HX_ASSERT(mkdir(c, 0700) == 0);
    CHECK(out_open(&o, a) == HX_EIO && strstr(hx_last_error(), "creating the temporary"));
    CHECK(rmdir(c) == 0 && holds(a, "g1\n"));

    /* Journals of a dead process: lines naming temporaries of others (kept), a short
     * one; a journal that cannot be opened (a link to itself). */
    long dead = dead_pid();
    snprintf(c, sizeof c, "%s.commit.%s.%ld", a, host, dead);
    snprintf(d, sizeof d, "%s.tmp.%s-other.%ld", b, host, dead);
    put(d, "another process's");
    char jt[3000];
    snprintf(jt, sizeof jt, "%s\t%s\n%s\tx\n", b, d, a);
    put(c, jt);
    CHECK(out_open(&o, a) == HX_OK);
    out_abort(&o);
    CHECK(access(d, F_OK) == 0 && access(c, F_OK) != 0);
    remove(d);
    HX_ASSERT(symlink(c, c) == 0);
    CHECK(out_open(&o, a) == HX_OK);
    out_abort(&o);
    CHECK(access(c, F_OK) != 0);

    /* Same-file corner cases: two different files; a missing name and a path too long;
     * files on different devices. */
    CHECK(!out_same_file(a, b) && !out_same_file(a, "/proc/self/stat"));
    static char longp[OUT_PATH_MAX + 10];
    memset(longp, 'p', sizeof longp - 1);
    CHECK(!out_same_file(tp(c, "absent1"), longp) && !out_same_file(longp, c));
    CHECK(out_refuse_input("eval", "-o", a, "--mesh", "/proc/self/stat") == HX_OK);

    /* Owner kept when only the group differs (only as root). */
    if (geteuid() == 0) {
        HX_ASSERT(chown(a, 0, 65534) == 0);
        CHECK(out_open(&o, a) == HX_OK);
        fputs("grp\n", o.fp);
        CHECK(out_commit(&o) == HX_OK && holds(a, "grp\n"));
        struct stat sa;
        CHECK(stat(a, &sa) == 0 && sa.st_uid == 0 && sa.st_gid == 65534);
    }
    remove(a);
    remove(b);
}

void test_out(void)
{
    snprintf(tdir, sizeof tdir, "/tmp/hx-out-XXXXXX");
    if (!mkdtemp(tdir)) {
        hxt_fail_msg(__FILE__, __LINE__, "mkdtemp failed");
        return;
    }
    int quiet = hx_set_quiet(1);
    test_commit();
    test_errors();
    test_same_file();
    test_sweep();
    test_signals();
    test_fault_sites();
    test_more();
    test_cov_extras();
    hx_set_quiet(quiet);
    DIR *d = opendir(tdir);
    char p[512];
    for (struct dirent *e; d && (e = readdir(d));)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            remove(tp(p, e->d_name));
    if (d)
        closedir(d);
    CHECK(rmdir(tdir) == 0);
}
