/* test_atomic_file.c - the tool's output writer (src/host/atomic_file.c).
 *
 * A regular file or a new path is replaced whole (temporary file + rename,
 * mode kept, nothing left behind on abort); a character device and a FIFO
 * are written through and stay what they were; a socket and a directory are
 * refused before anything is created; a symlink keeps pointing where it did
 * and its final target gets the data (created when the link dangles), and
 * /proc/self/fd/N of a pipe reaches the pipe; "-" is standard output,
 * flushed and left open.  Each case runs in its own
 * directory under $VVS_BUILDDIR.  The device cases need mknod (root) and are
 * skipped without it; the FIFO case forks and is skipped under qemu-user.
 */
#define _XOPEN_SOURCE 700 /* mknod, nftw, mkdtemp */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include "vvs/host/atomic_file.h"

#define FIFO_TIMEOUT_S 10u /* a reader or writer blocked longer than this is a failure */

static char dir[256];
static char pbuf[4][512];

/* dir/name in one of four rotating buffers (a test needs a few at once). */
static const char *in_dir(const char *name)
{
    static unsigned k;
    char *p = pbuf[k++ % 4];
    snprintf(p, sizeof pbuf[0], "%s/%s", dir, name);
    return p;
}

static int setup(void **st)
{
    const char *b = getenv("VVS_BUILDDIR");
    (void)st;
    snprintf(dir, sizeof dir, "%s/test_atomic_file.XXXXXX", b && *b ? b : "build");
    mkdir(b && *b ? b : "build", 0777);
    return mkdtemp(dir) ? 0 : -1;
}

static int rm_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(path);
}

static int teardown(void **st)
{
    (void)st;
    return nftw(dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static void put(const char *path, const char *text, mode_t mode)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(chmod(path, mode), 0);
}

/* The whole file (at most 4 KiB) as a string. */
static const char *slurp(const char *path)
{
    static char buf[4096];
    size_t n;
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return buf;
}

/* Entries of d other than . and .. */
static int entries(const char *d)
{
    int n = 0;
    struct dirent *e;
    DIR *h = opendir(d);
    assert_non_null(h);
    while ((e = readdir(h)) != NULL)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(h);
    return n;
}

static mode_t type_of(const char *path)
{
    struct stat st;
    assert_int_equal(lstat(path, &st), 0);
    return st.st_mode & S_IFMT;
}

/* Open path, write text, then commit (or abort when commit is 0). */
static vvs_err write_text(const char *path, const char *text, int commit, vvs_diag *d)
{
    vvs_atomic_file af;
    vvs_err e = vvs_atomic_open(&af, path, d);
    if (e != VVS_OK)
        return e;
    fputs(text, af.f);
    if (commit)
        return vvs_atomic_commit(&af, d);
    vvs_atomic_abort(&af);
    return VVS_OK;
}

static void test_new_path(void **state)
{
    vvs_diag d;
    struct stat st;
    mode_t old = umask(022);
    (void)state;
    assert_int_equal(write_text(in_dir("new.txt"), "fresh\n", 1, &d), VVS_OK);
    umask(old);
    assert_string_equal(slurp(in_dir("new.txt")), "fresh\n");
    assert_int_equal(stat(in_dir("new.txt"), &st), 0);
    assert_int_equal(st.st_mode & 0777, 0644);
    assert_int_equal(entries(dir), 1);
    assert_int_equal(write_text(in_dir("gone.txt"), "x", 0, &d), VVS_OK);
    assert_int_equal(entries(dir), 1);
}

static void test_replace_regular(void **state)
{
    vvs_diag d;
    struct stat st;
    mode_t old = umask(022);
    (void)state;
    put(in_dir("out.txt"), "old contents, longer than the new\n", 0640);
    assert_int_equal(write_text(in_dir("out.txt"), "new\n", 1, &d), VVS_OK);
    umask(old);
    assert_string_equal(slurp(in_dir("out.txt")), "new\n");
    assert_int_equal(stat(in_dir("out.txt"), &st), 0);
    assert_true(S_ISREG(st.st_mode));
    assert_int_equal(st.st_mode & 0777, 0640); /* the old file's mode, not the umask's */
    assert_int_equal(entries(dir), 1);
}

static void test_abort_keeps_file(void **state)
{
    vvs_atomic_file af;
    vvs_diag d;
    (void)state;
    put(in_dir("keep.txt"), "old\n", 0644);
    assert_int_equal(write_text(in_dir("keep.txt"), "partial", 0, &d), VVS_OK);
    assert_string_equal(slurp(in_dir("keep.txt")), "old\n");
    assert_int_equal(entries(dir), 1);
    /* a failed open leaves nothing to abort, and abort is still safe */
    assert_int_equal(vvs_atomic_open(&af, in_dir("no/such/dir/x"), &d), VVS_ERR_IO);
    assert_null(af.f);
    vvs_atomic_abort(&af);
    assert_int_equal(vvs_atomic_open(&af, "", &d), VVS_ERR_INVALID);
    assert_int_equal(entries(dir), 1);
}

/* A device node in dir; 0 (after a message) when this process may not make one. */
static int make_node(const char *name, unsigned minor)
{
    int fd;
    if (mknod(in_dir(name), S_IFCHR | 0666, makedev(1, minor)) != 0) {
        assert_int_equal(errno, EPERM);
        print_message("skipped: mknod needs root (CAP_MKNOD)\n");
        return 0;
    }
    fd = open(in_dir(name), O_WRONLY);
    if (fd < 0) {
        assert_int_equal(errno, EACCES);
        print_message("skipped: %s is on a nodev file system\n", dir);
        return 0;
    }
    close(fd);
    return 1;
}

static void test_char_device(void **state)
{
    vvs_diag d;
    struct stat st;
    (void)state;
    if (!make_node("null", 3) || !make_node("full", 7))
        skip();
    assert_int_equal(write_text(in_dir("null"), "into the void\n", 1, &d), VVS_OK);
    assert_int_equal(stat(in_dir("null"), &st), 0);
    assert_true(S_ISCHR(st.st_mode));
    assert_true(st.st_rdev == makedev(1, 3));
    assert_int_equal(write_text(in_dir("null"), "aborted\n", 0, &d), VVS_OK);
    assert_int_equal(type_of(in_dir("null")), S_IFCHR);
    /* a write that fails on the device is an error, and the node stays */
    assert_int_equal(write_text(in_dir("full"), "no space\n", 1, &d), VVS_ERR_IO);
    assert_non_null(strstr(d.msg, "write failed"));
    assert_int_equal(type_of(in_dir("full")), S_IFCHR);
    /* through a symlink: the link stays, the device is written */
    assert_int_equal(symlink("null", in_dir("to_null")), 0);
    assert_int_equal(write_text(in_dir("to_null"), "via link\n", 1, &d), VVS_OK);
    assert_int_equal(type_of(in_dir("to_null")), S_IFLNK);
    assert_int_equal(type_of(in_dir("null")), S_IFCHR);
    assert_int_equal(entries(dir), 3);
}

/* Child: open the FIFO for reading, copy everything to fd out, exit. */
static void fifo_reader(const char *fifo, int out)
{
    char buf[512];
    ssize_t n;
    int fd;
    alarm(FIFO_TIMEOUT_S);
    fd = open(fifo, O_RDONLY);
    if (fd < 0)
        _exit(2);
    while ((n = read(fd, buf, sizeof buf)) > 0)
        if (write(out, buf, (size_t)n) != n)
            _exit(3);
    _exit(n == 0 ? 0 : 4);
}

static void test_fifo(void **state)
{
    static const char text[] = "one line\nand another, read by the other end\n";
    char got[sizeof text + 16];
    const char *emu = getenv("VVS_TEST_EMULATED");
    int fd[2], status = 0, is_fifo;
    size_t n = 0;
    ssize_t r;
    vvs_err e;
    vvs_diag d;
    pid_t pid;
    (void)state;
    if (emu && emu[0] == '1') {
        print_message("skipped under emulation (fork)\n");
        skip();
    }
    assert_int_equal(mkfifo(in_dir("fifo"), 0600), 0);
    assert_int_equal(pipe(fd), 0);
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        close(fd[0]);
        fifo_reader(in_dir("fifo"), fd[1]);
    }
    close(fd[1]);
    alarm(FIFO_TIMEOUT_S); /* opening the FIFO waits for the reader */
    e = write_text(in_dir("fifo"), text, 1, &d);
    alarm(0);
    is_fifo = type_of(in_dir("fifo")) == S_IFIFO;
    if (!is_fifo)
        kill(pid, SIGKILL); /* its FIFO is gone: it would wait for the alarm */
    while (n < sizeof got && (r = read(fd[0], got + n, sizeof got - n)) > 0)
        n += (size_t)r;
    close(fd[0]);
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_int_equal(e, VVS_OK);
    assert_true(is_fifo);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    assert_int_equal(n, sizeof text - 1);
    assert_memory_equal(got, text, sizeof text - 1);
    assert_int_equal(entries(dir), 1);
}

/* /proc/self/fd/N of a pipe: a link whose contents ("pipe:[123]") are no
 * path; the kernel's lookup finds the pipe, which is written through. */
static void test_proc_fd(void **state)
{
    static const char text[] = "through the pipe\n";
    char path[64], got[64];
    int fd[2];
    ssize_t n;
    vvs_diag d;
    (void)state;
    assert_int_equal(pipe(fd), 0);
    snprintf(path, sizeof path, "/proc/self/fd/%d", fd[1]);
    if (access(path, F_OK) != 0) {
        close(fd[0]);
        close(fd[1]);
        print_message("skipped: no %s\n", path);
        skip();
    }
    assert_int_equal(write_text(path, text, 1, &d), VVS_OK);
    close(fd[1]);
    n = read(fd[0], got, sizeof got);
    close(fd[0]);
    assert_int_equal(n, sizeof text - 1);
    assert_memory_equal(got, text, sizeof text - 1);
}

static void test_socket(void **state)
{
    struct sockaddr_un sa;
    vvs_diag d;
    int s = socket(AF_UNIX, SOCK_STREAM, 0);
    (void)state;
    assert_true(s >= 0);
    memset(&sa, 0, sizeof sa);
    sa.sun_family = AF_UNIX;
    assert_true(strlen(in_dir("sock")) < sizeof sa.sun_path);
    strcpy(sa.sun_path, in_dir("sock"));
    assert_int_equal(bind(s, (const struct sockaddr *)&sa, sizeof sa), 0);
    assert_int_equal(write_text(in_dir("sock"), "x", 1, &d), VVS_ERR_IO);
    close(s);
    assert_non_null(strstr(d.msg, "is a socket"));
    assert_int_equal(type_of(in_dir("sock")), S_IFSOCK);
    assert_int_equal(entries(dir), 1);
}

static void test_directory(void **state)
{
    vvs_diag d;
    (void)state;
    assert_int_equal(mkdir(in_dir("d"), 0777), 0);
    assert_int_equal(write_text(in_dir("d"), "x", 1, &d), VVS_ERR_IO);
    assert_non_null(strstr(d.msg, "is a directory"));
    assert_int_equal(type_of(in_dir("d")), S_IFDIR);
    assert_int_equal(entries(dir), 1);
    assert_int_equal(entries(in_dir("d")), 0);
}

static void test_symlink(void **state)
{
    char link[64];
    ssize_t n;
    vvs_diag d;
    (void)state;
    /* top -> mid -> sub/../sub/target.txt, relative at every hop */
    assert_int_equal(mkdir(in_dir("sub"), 0777), 0);
    put(in_dir("sub/target.txt"), "old\n", 0600);
    assert_int_equal(symlink("../sub/target.txt", in_dir("sub/mid")), 0);
    assert_int_equal(symlink("sub/mid", in_dir("top")), 0);
    assert_int_equal(write_text(in_dir("top"), "new\n", 1, &d), VVS_OK);
    assert_int_equal(type_of(in_dir("top")), S_IFLNK);
    assert_int_equal(type_of(in_dir("sub/mid")), S_IFLNK);
    n = readlink(in_dir("top"), link, sizeof link - 1);
    assert_true(n > 0);
    link[n] = '\0';
    assert_string_equal(link, "sub/mid");
    assert_int_equal(type_of(in_dir("sub/target.txt")), S_IFREG);
    assert_string_equal(slurp(in_dir("sub/target.txt")), "new\n");
    assert_int_equal(entries(dir), 2);
    assert_int_equal(entries(in_dir("sub")), 2);
}

static void test_dangling_symlink(void **state)
{
    vvs_diag d;
    (void)state;
    assert_int_equal(symlink("made.txt", in_dir("dangle")), 0);
    assert_int_equal(write_text(in_dir("dangle"), "created\n", 1, &d), VVS_OK);
    assert_int_equal(type_of(in_dir("dangle")), S_IFLNK);
    assert_int_equal(type_of(in_dir("made.txt")), S_IFREG);
    assert_string_equal(slurp(in_dir("made.txt")), "created\n");
    /* a loop is an error, and nothing is created */
    assert_int_equal(symlink("loop2", in_dir("loop1")), 0);
    assert_int_equal(symlink("loop1", in_dir("loop2")), 0);
    assert_int_equal(write_text(in_dir("loop1"), "x", 1, &d), VVS_ERR_IO);
    assert_non_null(strstr(d.msg, "symbolic links"));
    assert_int_equal(entries(dir), 4);
}

/* Point fd 1 at path (the old fd 1 in *saved); back with restore_stdout. */
static void redirect_stdout(const char *path, int *saved)
{
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    assert_true(fd >= 0);
    fflush(stdout);
    *saved = dup(STDOUT_FILENO);
    assert_true(*saved >= 0);
    assert_int_equal(dup2(fd, STDOUT_FILENO), STDOUT_FILENO);
    close(fd);
}

static void restore_stdout(int saved)
{
    fflush(stdout);
    clearerr(stdout);
    dup2(saved, STDOUT_FILENO);
    close(saved);
}

static void test_stdout(void **state)
{
    char cwd[512];
    vvs_atomic_file af;
    vvs_err opened, committed, full = VVS_OK;
    int saved, same, still_open, have_full = access("/dev/full", W_OK) == 0;
    vvs_diag d;
    (void)state;
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir(dir), 0); /* a file named "-" would land here */
    redirect_stdout("captured", &saved);
    opened = vvs_atomic_open(&af, "-", &d);
    same = opened == VVS_OK && af.f == stdout;
    if (opened == VVS_OK) {
        fputs("on stdout\n", af.f);
        committed = vvs_atomic_commit(&af, &d);
    } else {
        committed = opened;
    }
    still_open = fputs("after\n", stdout) >= 0 && fflush(stdout) == 0;
    restore_stdout(saved);
    if (have_full) {
        redirect_stdout("/dev/full", &saved);
        full = write_text("-", "lost\n", 1, &d);
        restore_stdout(saved);
    }
    assert_int_equal(chdir(cwd), 0);
    if (have_full)
        assert_int_equal(full, VVS_ERR_IO); /* the flush failed */
    assert_int_equal(opened, VVS_OK);
    assert_true(same);
    assert_int_equal(committed, VVS_OK);
    assert_true(still_open);
    assert_string_equal(slurp(in_dir("captured")), "on stdout\nafter\n");
    assert_int_equal(entries(dir), 1);
}

int main(void)
{
#define T(f) cmocka_unit_test_setup_teardown(f, setup, teardown)
    const struct CMUnitTest tests[] = {
        T(test_new_path),    T(test_replace_regular), T(test_abort_keeps_file),
        T(test_char_device), T(test_fifo),            T(test_proc_fd),
        T(test_socket),
        T(test_directory),   T(test_symlink),         T(test_dangling_symlink),
        T(test_stdout),
    };
#undef T
    return cmocka_run_group_tests(tests, NULL, NULL);
}
