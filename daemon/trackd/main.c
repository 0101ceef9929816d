/* trackd: the gateway daemon. Options, config (re)loading, the run. See trackd.8. */
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app.h"
#include "config.h"
#include "log.h"
#include "reload.h"
#include "loop.h"
#include "notify.h"
#include "source.h"
#include "errbuf.h"

#ifndef TRKD_RELEASE
#define TRKD_RELEASE "0.0.0"
#endif
#define TRKD_DEFAULT_CONFIG "/etc/trackd/trackd.yaml"

enum { EXIT_CONFIG = 1, EXIT_USAGE = 2, EXIT_RUNTIME = 3 };

/* Command-line settings that override the file, re-applied after every reload. */
typedef struct prv_opts {
    const char *config;
    const char *replay;
    const char *speed;
    const char *record;
    const char *pcap;
    const char *level;
    const char *site;
    int measurements;
    int check;
    char command[1024]; /**< argv joined, for a recording's header */
} prv_opts_t;

/* argv as one shell-readable line: words with anything but safe characters are quoted. */
static void prv_command_line(int argc, char **argv, char *out, size_t cap)
{
    size_t n = 0;

    out[0] = '\0';
    for (int i = 0; i < argc && n + 1 < cap; i++) {
        const char *w = argv[i];
        int plain = w[0] != '\0' && strspn(w, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                              "0123456789_-+=./:,@%") == strlen(w);
        if (i && n + 1 < cap)
            out[n++] = ' ';
        if (!plain && n + 1 < cap)
            out[n++] = '\'';
        for (; *w && n + 5 < cap; w++) {
            if (*w == '\'') {
                memcpy(out + n, "'\\''", 4); /* close, escaped quote, reopen */
                n += 4;
            } else if (*w != '\n' && *w != '\r') {
                out[n++] = *w;
            }
        }
        if (!plain && n + 1 < cap)
            out[n++] = '\'';
        out[n] = '\0';
    }
}

static void prv_usage(FILE *f)
{
    fprintf(f, "usage: trackd [options]\n"
               "Indoor location tracking gateway: reads sniffer reports from serial ports, CAN,\n"
               "captures and other gateways over MQTT, tracks every configured entity, publishes\n"
               "positions (JSON lines on stdout).\n\n"
               "  -c, --config FILE    configuration file (default " TRKD_DEFAULT_CONFIG ")\n"
               "      --check-config   validate the configuration, the site file, the calibration\n"
               "                       state (calibration.state_dir), the learned map a start\n"
               "                       would resume (learning.output) and the memory bound\n"
               "                       (memory_max), then exit\n"
               "  -r, --replay FILE    replay a capture (trk-capture), or a CSV log t,ap,tag,rssi on its\n"
               "                       own clock, instead of the configured sources\n"
               "      --speed S        replay speed: fast (virtual clock, default), real, or a factor\n"
               "      --record FILE    record every byte read into a capture file\n"
               "      --pcap FILE      export every decoded frame as pcapng (link type 283, Wireshark)\n"
               "      --site FILE      compiled site file (overrides the config's site)\n"
               "      --measurements   also print the aggregator's MEASUREMENT objects\n"
               "  -l, --log-level L    error, warning, info (default) or debug\n"
               "  -N, --foreground     stay in the foreground (trackd never forks; accepted for habit)\n"
               "      --list-ports     list serial ports, USB VID:PID and recognised sniffers\n"
               "      --list-adapters  list the adapters (sniffer protocols)\n"
               "  -V, --version        print the version\n"
               "  -h, --help           this help\n\n"
               "Signals: SIGHUP reloads the configuration; SIGUSR1 logs the counters (inputs, losses,\n"
               "outputs); SIGTERM/SIGINT flush the smoothed output and exit 0, waiting at most\n"
               "output.exit_wait per slow reader. No output blocks trackd: each has a bounded buffer\n"
               "(stdout: new lines are dropped and counted when it is full). Socket clients may send\n"
               "STATS for the counters. "
               "Exit status: 0 ok, 1 configuration error, 2 usage, 3 runtime error.\n");
}

static int prv_load(const prv_opts_t *o, trkd_config_t *c)
{
    char err[TRKD_ERR_MAX];
    trkd_log_level_t lv;
    trk_status_t st = trkd_config_load(c, o->config, err, sizeof err);

    if (st != TRK_OK) {
        fprintf(stderr, "trackd: %s\n", err);
        trkd_config_free(c);
        return -1;
    }
    if (o->replay) {
        trkd_source_cfg_t *s = &c->sources[0];
        memset(s, 0, sizeof *s);
        c->n_sources = 1;
        s->type = TRKD_SRC_REPLAY;
        snprintf(s->name, sizeof s->name, "replay");
        snprintf(s->device, sizeof s->device, "%s", o->replay);
    }
    if (o->speed) {
        for (unsigned i = 0; i < c->n_sources; i++) {
            trkd_source_cfg_t *s = &c->sources[i];
            if (s->type != TRKD_SRC_REPLAY)
                continue;
            if (strcmp(o->speed, "fast") == 0)
                s->speed = 0;
            else if (strcmp(o->speed, "real") == 0)
                s->speed = 1;
            else
                s->speed = atof(o->speed);
        }
    }
    if (o->site)
        snprintf(c->site, sizeof c->site, "%s", o->site);
    if (o->record)
        snprintf(c->record, sizeof c->record, "%s", o->record);
    if (o->pcap)
        snprintf(c->pcap, sizeof c->pcap, "%s", o->pcap);
    snprintf(c->command, sizeof c->command, "%s", o->command);
    if (o->measurements)
        c->out_measurements = 1;
    if (o->level && trkd_log_parse_level(o->level, &lv) == 0)
        c->log_level = (int)lv;
    st = trkd_config_check(c, err, sizeof err);
    if (st != TRK_OK) {
        fprintf(stderr, "trackd: %s\n", err);
        trkd_config_free(c);
        return -1;
    }
    return 0;
}

/* Started with stdin, stdout or stderr closed, the next open() would take that number and
 * JSON lines or log lines would land in a capture, a socket or the signal pipe. */
/* trkd_reload()'s loader: the file again, with the same command-line overrides. */
static int prv_reload_load(void *user, trkd_config_t *c)
{
    return prv_load((const prv_opts_t *)user, c);
}

static void prv_std_fds(void)
{
    for (int fd = 0; fd <= 2; fd++)
        if (fcntl(fd, F_GETFD) < 0 && errno == EBADF && open("/dev/null", O_RDWR) != fd)
            _exit(EXIT_RUNTIME);
}

int main(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"config", required_argument, NULL, 'c'},
        {"check-config", no_argument, NULL, 'C'},
        {"replay", required_argument, NULL, 'r'},
        {"speed", required_argument, NULL, 'S'},
        {"record", required_argument, NULL, 'R'},
        {"pcap", required_argument, NULL, 'p'},
        {"site", required_argument, NULL, 's'},
        {"measurements", no_argument, NULL, 'M'},
        {"log-level", required_argument, NULL, 'l'},
        {"foreground", no_argument, NULL, 'N'},
        {"list-ports", no_argument, NULL, 'P'},
        {"list-adapters", no_argument, NULL, 'A'},
        {"version", no_argument, NULL, 'V'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    prv_opts_t o;
    trkd_config_t *cfg;
    trkd_app_t *app;
    trkd_log_level_t lv;
    int ch, rc = 0;

    prv_std_fds();
    memset(&o, 0, sizeof o);
    o.config = TRKD_DEFAULT_CONFIG;
    prv_command_line(argc, argv, o.command, sizeof o.command);
    while ((ch = getopt_long(argc, argv, "c:r:l:NVh", longopts, NULL)) != -1) {
        switch (ch) {
        case 'c': o.config = optarg; break;
        case 'C': o.check = 1; break;
        case 'r': o.replay = optarg; break;
        case 'S':
            if (strcmp(optarg, "fast") != 0 && strcmp(optarg, "real") != 0 && atof(optarg) <= 0) {
                fprintf(stderr, "trackd: --speed: expected fast, real or a factor > 0\n");
                return EXIT_USAGE;
            }
            o.speed = optarg;
            break;
        case 'R': o.record = optarg; break;
        case 'p': o.pcap = optarg; break;
        case 's': o.site = optarg; break;
        case 'M': o.measurements = 1; break;
        case 'l':
            if (trkd_log_parse_level(optarg, &lv) != 0) {
                fprintf(stderr, "trackd: --log-level: expected error, warning, info or debug\n");
                return EXIT_USAGE;
            }
            o.level = optarg;
            break;
        case 'N': break;
        case 'P': {
            int n = trkd_serial_list(stdout);
            if (n < 0) {
                fprintf(stderr, "trackd: cannot enumerate serial ports\n");
                return EXIT_RUNTIME;
            }
            if (n == 0)
                fprintf(stderr, "trackd: no serial ports found\n");
            return 0;
        }
        case 'A':
            for (size_t i = 0; i < trka_adapter_count(); i++)
                printf("%-10s %s\n", trka_adapter_name(trka_adapter_at(i)),
                       trka_adapter_description(trka_adapter_at(i)));
            return 0;
        case 'V': printf("trackd %s\n", TRKD_RELEASE); return 0;
        case 'h': prv_usage(stdout); return 0;
        default: prv_usage(stderr); return EXIT_USAGE;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "trackd: unexpected argument '%s'\n", argv[optind]);
        prv_usage(stderr);
        return EXIT_USAGE;
    }
    cfg = calloc(1, sizeof *cfg);
    app = calloc(1, sizeof *app);
    if (!cfg || !app) {
        fprintf(stderr, "trackd: out of memory\n");
        free(cfg);
        free(app);
        return EXIT_RUNTIME;
    }
    if (prv_load(&o, cfg) != 0) {
        free(cfg);
        free(app);
        return EXIT_CONFIG;
    }
    trkd_log_set_level((trkd_log_level_t)cfg->log_level);
    if (o.check) {
        /* Also load the site and the capture header: a config that names a missing or
         * damaged file is not valid. No port is opened. */
        rc = trkd_app_init(app, cfg, 0) == TRK_OK ? 0 : EXIT_CONFIG;
        trkd_app_free(app);
        if (rc == 0)
            printf("%s: configuration ok (%u sources, %u entities)\n", o.config, cfg->n_sources,
                   cfg->n_entities);
        trkd_config_free(cfg);
        free(cfg);
        free(app);
        return rc;
    }
    if (trkd_loop_signals() != 0 || trkd_app_init(app, cfg, 1) != TRK_OK) {
        trkd_app_free(app);
        trkd_config_free(cfg);
        free(cfg);
        free(app);
        return EXIT_CONFIG;
    }
    trkd_log(TRKD_LOG_INFO, "trackd %s started: %u sources, %u entities", TRKD_RELEASE, app->n_sources,
             cfg->n_entities);
    trkd_app_open_sources(app);
    (void)trkd_notify("READY=1");
    for (;;) {
        trkd_loop_result_t r = trkd_loop_run(app);
        if (r == TRKD_LOOP_RELOAD) {
            if (trkd_reload(&app, &cfg, prv_reload_load, &o, o.config) == TRKD_RELOAD_FATAL) {
                rc = EXIT_RUNTIME;
                break;
            }
            continue;
        }
        if (r == TRKD_LOOP_ERROR)
            rc = EXIT_RUNTIME;
        if (r == TRKD_LOOP_STOP)
            trkd_log(TRKD_LOG_INFO, "stopping: flushing smoothed positions");
        (void)trkd_notify("STOPPING=1");
        trkd_app_finish(app);
        break;
    }
    trkd_app_stats(app);
    trkd_app_free(app);
    trkd_config_free(cfg);
    free(app);
    free(cfg);
    return rc;
}
