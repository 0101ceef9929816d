/* The bounded non-blocking output (sink.h) on real descriptors: a pipe nobody reads, a pipe
 * whose reader left, a file under a size limit (RLIMIT_FSIZE), and the bounded close. */
#include <errno.h>
#include <fcntl.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "recfile.h"
#include "sink.h"

static int count_logs;

static void logfn(void *user, trkd_log_level_t prio, const char *msg)
{
    (void)user;
    (void)prio;
    (void)msg;
    count_logs++;
}

static const trkd_pub_log_t LOG = {logfn, NULL};

/* Line i: "line NNNNNN " padded with 'x' to 100 bytes including the newline. */
static void make_line(char *b, unsigned i)
{
    memset(b, 'x', 100);
    snprintf(b, 100, "line %06u ", i);
    b[strlen(b)] = 'x';
    b[99] = '\n';
}

static void test_stalled_pipe_drops_newest_whole_lines(void **state)
{
    trkd_sink_t s;
    int p[2];
    char line[100], got[100];
    unsigned i, accepted = 0, dropped = 0;
    FILE *r;

    (void)state;
    assert_int_equal(pipe(p), 0);
    count_logs = 0;
    assert_int_equal(trkd_sink_init(&s, p[1], 1, "test", TRKD_SINK_MIN_BUF, &LOG), TRK_OK);
    /* Nobody reads: the pipe (64 KiB on Linux) and the buffer fill, then lines are dropped,
     * and not one call waits. */
    for (i = 0; i < 3000; i++) {
        trk_status_t st;

        make_line(line, accepted);
        st = trkd_sink_write(&s, line, sizeof line);
        assert_true(st == TRK_OK || st == TRK_E_NOMEM);
        if (st == TRK_OK)
            accepted++;
        else
            dropped++;
    }
    assert_true(dropped > 0);
    assert_int_equal(s.st.dropped, dropped);
    assert_int_equal(s.st.records, accepted);
    assert_true(count_logs >= 1); /* the first drop is reported at once */
    assert_true(trkd_sink_pending(&s) > 0);
    /* The reader comes back: it gets every accepted line whole and in order. */
    r = fdopen(p[0], "r");
    assert_non_null(r);
    for (i = 0; i < accepted; i++) {
        if (i % 200 == 0) {
            struct pollfd pf;
            assert_int_equal(trkd_sink_pollfds(&s, &pf, 1), trkd_sink_pending(&s) ? 1 : 0);
            (void)trkd_sink_flush(&s);
        }
        if (fread(got, 1, sizeof got, r) != sizeof got) {
            (void)trkd_sink_flush(&s);
            fail_msg("short read at line %u", i);
        }
        make_line(line, i);
        assert_memory_equal(got, line, sizeof line);
        (void)trkd_sink_flush(&s);
    }
    assert_int_equal(trkd_sink_pending(&s), 0);
    /* And a fresh line goes straight through. */
    make_line(line, accepted);
    assert_int_equal(trkd_sink_write(&s, line, sizeof line), TRK_OK);
    assert_int_equal(fread(got, 1, sizeof got, r), sizeof got);
    assert_memory_equal(got, line, sizeof line);
    assert_int_equal(trkd_sink_close(&s, 0), 0);
    fclose(r);
}

/* The descriptor the sink writes is non-blocking; whoever shares the original file
 * description (the shell, stderr on the same pipe or journal socket) is not changed. */
static void test_shared_description_stays_blocking(void **state)
{
    trkd_sink_t s;
    int p[2], sp[2], keep;
    char line[100];
    unsigned dropped = 0;

    (void)state;
    assert_int_equal(pipe(p), 0);
    keep = dup(p[1]); /* like stderr pointing at the same pipe */
    assert_int_equal(trkd_sink_init(&s, p[1], 1, "test", TRKD_SINK_MIN_BUF, &LOG), TRK_OK);
    assert_true(fcntl(p[1], F_GETFL) & O_NONBLOCK);
    assert_false(fcntl(keep, F_GETFL) & O_NONBLOCK);
    (void)trkd_sink_close(&s, 0);
    close(keep);
    close(p[0]);

    /* A socket (the journal's stream) stays blocking and is still never waited for. */
    assert_int_equal(socketpair(AF_UNIX, SOCK_STREAM, 0, sp), 0);
    assert_int_equal(trkd_sink_init(&s, sp[1], 1, "test", TRKD_SINK_MIN_BUF, &LOG), TRK_OK);
    assert_false(fcntl(sp[1], F_GETFL) & O_NONBLOCK);
    make_line(line, 0);
    for (int i = 0; i < 20000; i++)
        if (trkd_sink_write(&s, line, sizeof line) == TRK_E_NOMEM)
            dropped++;
    assert_true(dropped > 0);
    assert_int_equal(s.st.stop_errno, 0);
    (void)trkd_sink_close(&s, 0);
    close(sp[0]);
}

static void test_reader_gone_stops(void **state)
{
    trkd_sink_t s;
    int p[2];
    char line[100];

    (void)state;
    signal(SIGPIPE, SIG_IGN);
    assert_int_equal(pipe(p), 0);
    close(p[0]);
    assert_int_equal(trkd_sink_init(&s, p[1], 1, "test", 0, &LOG), TRK_OK);
    make_line(line, 0);
    assert_int_equal(trkd_sink_write(&s, line, sizeof line), TRK_E_IO);
    assert_int_equal(s.st.stop_errno, EPIPE);
    assert_false(trkd_sink_running(&s));
    assert_int_equal(trkd_sink_write(&s, line, sizeof line), TRK_E_IO);
    assert_int_equal(s.st.records, 1); /* taken, then lost to the error */
    assert_int_equal(s.st.lost, 1);
    assert_int_equal(s.st.dropped, 1); /* refused: the sink had stopped */
    assert_int_equal(trkd_sink_close(&s, 0), -1);
}

/* `ulimit -f`: the write fails with EFBIG (SIGXFSZ ignored, as trackd does) and the file is
 * cut back to the last whole record. */
static void test_file_size_limit_ends_on_record(void **state)
{
    char path[] = "/tmp/trkd-sink-XXXXXX";
    struct rlimit old, lim;
    trkd_sink_t s;
    char rec[300];
    struct stat sb;
    int fd, i, stopped = 0;

    (void)state;
    fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    signal(SIGXFSZ, SIG_IGN);
    assert_int_equal(getrlimit(RLIMIT_FSIZE, &old), 0);
    lim = old;
    lim.rlim_cur = 10000;
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &lim), 0);
    assert_int_equal(trkd_sink_create(&s, path, "record", 0, &LOG), TRK_OK);
    memset(rec, 'r', sizeof rec);
    rec[sizeof rec - 1] = '\n';
    for (i = 0; i < 100 && !stopped; i++) {
        if (trkd_sink_write(&s, rec, sizeof rec) != TRK_OK || trkd_sink_flush(&s) != 0)
            stopped = 1;
    }
    assert_true(stopped);
    assert_int_equal(s.st.stop_errno, EFBIG);
    assert_int_equal(stat(path, &sb), 0);
    assert_int_equal(sb.st_size % (off_t)sizeof rec, 0);
    assert_int_equal(sb.st_size, 33 * (off_t)sizeof rec); /* 9900 of 10000 bytes */
    (void)trkd_sink_close(&s, 0);

    /* A batch of many records written at once and cut in its middle: still whole records. */
    assert_int_equal(trkd_sink_create(&s, path, "record", 0, &LOG), TRK_OK);
    for (i = 0; i < 100; i++)
        assert_int_equal(trkd_sink_write(&s, rec, sizeof rec), TRK_OK); /* batched, not written yet */
    assert_int_equal(stat(path, &sb), 0);
    assert_int_equal(sb.st_size, 0);
    assert_int_equal(trkd_sink_flush(&s), -1);
    assert_int_equal(s.st.stop_errno, EFBIG);
    assert_int_equal(stat(path, &sb), 0);
    assert_int_equal(sb.st_size, 33 * (off_t)sizeof rec);
    assert_int_equal(s.st.lost, 100 - 33);
    (void)trkd_sink_close(&s, 0);
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &old), 0);
    unlink(path);
}

static void test_close_is_bounded(void **state)
{
    trkd_sink_t s;
    int p[2];
    char line[100];
    struct timespec t0, t1;
    double dt;

    (void)state;
    assert_int_equal(pipe(p), 0);
    assert_int_equal(trkd_sink_init(&s, p[1], 1, "test", TRKD_SINK_MIN_BUF, &LOG), TRK_OK);
    make_line(line, 0);
    for (int i = 0; i < 1000; i++)
        (void)trkd_sink_write(&s, line, sizeof line);
    assert_true(trkd_sink_pending(&s) > 0);
    clock_gettime(CLOCK_MONOTONIC, &t0);
    assert_int_equal(trkd_sink_close(&s, 300), -1);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    dt = (double)(t1.tv_sec - t0.tv_sec) + (double)(t1.tv_nsec - t0.tv_nsec) * 1e-9;
    assert_true(dt < 5.0); /* generous: the bound is 0.3 s */
    assert_true(s.st.unwritten > 0);
    assert_true(s.st.lost > 0 && s.st.lost <= s.st.records);
    close(p[0]);
}

/* The recording's path: records formatted with stdio, written whole, in batches flushed
 * once per second of the caller's clock; a record too long for one unit is dropped whole. */
static void test_recfile_batches_and_limits(void **state)
{
    char dir[] = "/tmp/trkd-recfile-XXXXXX", path[64], fifo[64];
    static trkd_recfile_t r;
    struct stat sb;
    FILE *f;

    (void)state;
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/rec", dir);
    assert_int_equal(trkd_recfile_open(&r, path, "record", 0, &LOG), TRK_OK);
    assert_true(trkd_recfile_on(&r));
    f = trkd_recfile_begin(&r);
    assert_non_null(f);
    fprintf(f, "line %d\n", 1);
    assert_int_equal(trkd_recfile_end(&r), TRK_OK);
    trkd_recfile_tick(&r, 500000); /* within the first second: still batched */
    assert_int_equal(stat(path, &sb), 0);
    assert_int_equal(sb.st_size, 0);
    f = trkd_recfile_begin(&r);
    fprintf(f, "line %d\n", 2);
    assert_int_equal(trkd_recfile_end(&r), TRK_OK);
    trkd_recfile_tick(&r, 900000);
    assert_int_equal(stat(path, &sb), 0);
    assert_int_equal(sb.st_size, 0);
    trkd_recfile_tick(&r, 1600000);
    assert_int_equal(stat(path, &sb), 0);
    assert_int_equal(sb.st_size, 14);
    f = trkd_recfile_begin(&r);
    for (int i = 0; i < TRKD_RECFILE_REC_MAX / 8 + 1; i++)
        fputs("records\n", f); /* 8 bytes a line: one line more than a record may hold */
    assert_int_equal(trkd_recfile_end(&r), TRK_E_RANGE);
    assert_int_equal(r.sink.st.dropped, 1);
    assert_int_equal(trkd_recfile_close(&r, 0), -1); /* a record was lost: say so */
    assert_int_equal(stat(path, &sb), 0);
    assert_int_equal(sb.st_size, 14);
    assert_null(trkd_recfile_begin(&r));
    unlink(path);

    /* A FIFO nobody reads: refused at once (ENXIO), never a hang in open(). */
    snprintf(fifo, sizeof fifo, "%s/fifo", dir);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    assert_int_equal(trkd_recfile_open(&r, fifo, "pcap", 0, &LOG), TRK_E_IO);
    assert_int_equal(errno, ENXIO);
    unlink(fifo);
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stalled_pipe_drops_newest_whole_lines),
        cmocka_unit_test(test_shared_description_stays_blocking),
        cmocka_unit_test(test_reader_gone_stops),
        cmocka_unit_test(test_file_size_limit_ends_on_record),
        cmocka_unit_test(test_close_is_bounded),
        cmocka_unit_test(test_recfile_batches_and_limits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
