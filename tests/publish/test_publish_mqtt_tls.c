/* The MQTT publisher over TLS with a password file, against a real mosquitto broker
 * (mqtt_harness.h) whose self-signed certificate for 127.0.0.1 is the CA: a wrong password is
 * refused and retried without blocking, the right one connects and publishes. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "mqtt_harness.h"

/* Run a shell command (native tools: openssl, mosquitto_passwd); 0 on success. */
static int run_sh(char *cmd)
{
    char *argv[] = {"sh", "-c", cmd, NULL};
    pid_t pid;
    int st = -1;

    if (posix_spawn(&pid, "/bin/sh", NULL, NULL, argv, environ) != 0)
        return -1;
    waitpid(pid, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* TLS (the broker's self-signed certificate for 127.0.0.1 is the CA) and a password file:
 * a wrong password is refused and retried without blocking, the right one connects. */
static void test_mqtt_tls_password(void **state)
{
    char cmd[1024], ca[128], key[128], pwfile[128];
    trkd_mqtt_cfg_t cfg;
    trkd_mqtt_t *m = NULL;
    trkd_position_t p = pos("alice", "lab", TRKD_KIND_RT);
    sub_t *a;
    FILE *f;
    int i;

    (void)state;
    if (access(MOSQUITTO_BIN, X_OK) != 0 || access("/usr/bin/openssl", X_OK) != 0 ||
        access("/usr/bin/mosquitto_passwd", X_OK) != 0)
        skip();
    snprintf(ca, sizeof ca, "%s/server.crt", g_dir);
    snprintf(key, sizeof key, "%s/server.key", g_dir);
    snprintf(pwfile, sizeof pwfile, "%s/passwd", g_dir);
    snprintf(cmd, sizeof cmd,
             "openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=127.0.0.1 "
             "-addext subjectAltName=IP:127.0.0.1 -keyout %s -out %s >/dev/null 2>&1 && "
             "touch %s && mosquitto_passwd -b %s trackd s3cret >/dev/null 2>&1",
             key, ca, pwfile, pwfile);
    assert_int_equal(run_sh(cmd), 0);
    /* mosquitto started as root drops to its own user, which must read these test files */
    chmod(g_dir, 0755);
    chmod(ca, 0644);
    chmod(key, 0644);
    chmod(pwfile, 0644);
    f = fopen(g_conf, "w");
    assert_non_null(f);
    fprintf(f,
            "listener %d 127.0.0.1\ncafile %s\ncertfile %s\nkeyfile %s\n"
            "allow_anonymous false\npassword_file %s\npersistence false\n",
            g_port, ca, ca, key, pwfile);
    fclose(f);
    start_broker();

    memset(&cfg, 0, sizeof cfg);
    cfg.port = g_port;
    cfg.ca_file = ca;
    cfg.username = "trackd";
    cfg.password = "wrong";
    cfg.backoff_min_ms = 20;
    cfg.backoff_max_ms = 40;
    cfg.log.fn = log_fn;
    assert_int_equal(trkd_mqtt_open(&cfg, &m), TRK_OK);
    WAIT_UNTIL(stats(m).disconnects >= 2, m, NULL, NULL); /* refused, retried, refused */
    assert_int_equal(stats(m).connects, 0);
    trkd_mqtt_close(m);

    cfg.password = "s3cret";
    assert_int_equal(trkd_mqtt_open(&cfg, &m), TRK_OK);
    WAIT_UNTIL(stats(m).connected, m, NULL, NULL);
    a = sub_new_opts("test-sub-tls", ca, "trackd", "s3cret");
    assert_int_equal(trkd_mqtt_position(m, &p), TRK_OK);
    WAIT_UNTIL(sub_find(a, 0, "trackd/alice/state", "lab") >= 0, m, a, NULL);
    for (i = 0; i < 5; i++)
        pump(m, a, NULL);
    trkd_mqtt_close(m);
    sub_free(a);
    stop_broker();
    unlink(ca);
    unlink(key);
    unlink(pwfile);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_mqtt_tls_password, setup, teardown),
    };
    signal(SIGPIPE, SIG_IGN);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
