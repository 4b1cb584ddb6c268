/* out.h: output files that are never lost, never partial and never silent.
 *
 * out_open(o, PATH) writes to a temporary PATH.tmp.HOST.PID next to PATH (after
 * following symbolic links: a link is written through to its target and stays a
 * link); out_commit checks, flushes and fsyncs it, renames it onto PATH and fsyncs
 * the directory, keeping the mode (and, when allowed, the owner) of the file it
 * replaces.  A failed or interrupted command leaves the previous PATH untouched.
 *
 * A command with several outputs commits them together (out_commit_all): every
 * temporary is written, checked, flushed to disk and closed before the first
 * rename, so a write error (disk full, /dev/full, a quota) replaces nothing.  Only
 * a crash between two renames can leave a mixed state; a group of two or more
 * files therefore writes a journal FIRST.commit.HOST.PID (one line per output:
 * target and temporary) before renaming and removes it afterwards, and the next
 * out_open in that directory reports "harness: warning: ... mixed state ..."
 * naming the outputs that were and were not replaced.
 *
 * Never silent: every error is one line naming the file and the reason
 * ("cannot write out.tsv: No space left on device").  path "-" means standard
 * output ("standard output" in messages); an existing path that is not a regular
 * file (/dev/null, /dev/full, a pipe) is written directly, never replaced.
 *
 * Cleanup: the temporaries of open outputs are registered; SIGINT, SIGTERM, SIGHUP
 * and SIGPIPE remove them (async-signal-safe unlink only) and re-raise the signal
 * with its default action; an exit() from inside a library (libgomp's "Thread
 * creation failed") removes them too (atexit) and reports one line.  A process that
 * was killed (SIGKILL, power loss) leaves its temporary behind: out_open sweeps the
 * target's directory of temporaries named *.tmp.HOST.PID with this host's name
 * whose PID is no longer alive (kill(pid, 0) fails with ESRCH); a temporary of a
 * live process, or of another host on a shared file system, is never touched.
 *
 * Test hooks (environment; for scripts/hostile.sh):
 *   HX_TEST_KILL_AFTER=N    raise a signal right after the N-th line ('\n') written
 *                           to outputs (counted over all outputs of the process;
 *                           outputs are line-buffered while it is set)
 *   HX_TEST_KILL_AT=commit  raise it after every temporary is synced, before the
 *                  rename   first rename / after the first rename of a group
 *   HX_TEST_KILL_SIGNAL=TERM|INT|HUP|KILL   which signal (default TERM)
 *   HX_TEST_FAULT=SITE[:N]  the N-th call (every call without :N) of one system
 *                           call site fails with EIO: fsync, close, journal,
 *                           journal_write, journal_sync, rename, fsync_dir; or,
 *                           with ENOMEM, the N-th allocation: alloc (the
 *                           stream's memory here, and every hx_alloc; hx.h).
 *                           Read once at start-up; tests re-arm it with
 *                           hx_fault_set (the error paths of test_out.c)         */
#ifndef OUT_H
#define OUT_H

#include <stdio.h>

#define OUT_PATH_MAX 4096

enum { OUT_NONE = 0, OUT_TEMP, OUT_DIRECT, OUT_STDOUT };

typedef struct {
    FILE *fp;                   /* write here */
    int kind;                   /* OUT_* */
    int slot;                   /* registry slot (OUT_TEMP), else -1 */
    void *ck;                   /* the stream's cookie (fd, first errno) */
    char path[OUT_PATH_MAX];    /* as given, for messages */
    char target[OUT_PATH_MAX];  /* symbolic links followed: what is replaced */
    char tmp[OUT_PATH_MAX + 160];   /* target ".tmp." host "." pid: always fits */
} out_file;

/* Open PATH for writing (see above).  HX_OK, or HX_EIO / HX_EINVAL after one line
 * (cannot create the temporary, PATH already open as another output of this
 * process, too many outputs).                                                    */
int out_open(out_file *o, const char *path);

/* Commit one output: out_commit_all(&o, 1). */
int out_commit(out_file *o);

/* Commit os[0 .. n-1] together (all or nothing up to a crash between renames, see
 * above).  NULL entries and entries already committed or aborted are skipped.
 * On a write error every temporary is removed, nothing is replaced, HX_EIO after
 * one line naming the file and the reason.                                       */
int out_commit_all(out_file *const *os, int n);

/* Close and remove the temporary (idempotent; a zeroed out_file is fine). */
void out_abort(out_file *o);
void out_abort_all(out_file *const *os, int n);

/* Refuse an output that is an input: HX_EINVAL "CMD: OUT_WHAT OUT is the same file
 * as IN_WHAT IN; refusing to overwrite an input" when both exist and are one file
 * (same device and inode: through links, hard links, other spellings).         */
int out_refuse_input(const char *cmd, const char *out_what, const char *out_path,
                     const char *in_what, const char *in_path);

/* 1 when paths a and b name the same regular file, existing or not (same inode, or
 * the same path once links and the directory are resolved); "-" and existing
 * non-regular files (devices, pipes) never count as the same.                  */
int out_same_file(const char *a, const char *b);

/* Standard output after a command that printed to it (help, list, orders): flush,
 * and on a write error report "CMD: cannot write standard output: REASON" and
 * return HX_EIO (clearing the error so that later writes are checked afresh).  */
int out_stdout_check(const char *cmd);

/* Remove stale temporaries (this host, dead PID) in the directory of path now. */
void out_sweep(const char *path);

#endif
