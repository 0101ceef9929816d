/* The live map's page files and where they are found: see webpage.h and web.h. */
#include "webpage.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "web.h"

static trk_status_t prv_read_file(const trkd_pub_log_t *log, const char *root, trkd_webfile_t *f)
{
    char path[PATH_MAX];
    FILE *fp;
    long n;

    snprintf(path, sizeof path, "%s/%s", root, f->name);
    fp = fopen(path, "rb");
    if (fp == NULL || fseek(fp, 0, SEEK_END) != 0 || (n = ftell(fp)) < 0 || n > (long)TRKD_WEBPAGE_MAX_FILE ||
        fseek(fp, 0, SEEK_SET) != 0 || (f->data = malloc((size_t)n + 1)) == NULL ||
        fread(f->data, 1, (size_t)n, fp) != (size_t)n) {
        trkd_pub_logf(log, TRKD_LOG_ERROR, "web: cannot read %s: %s", path,
                      fp == NULL ? strerror(errno) : "read error or over 1 MiB");
        if (fp != NULL)
            fclose(fp);
        return TRK_E_IO;
    }
    fclose(fp);
    f->len = (size_t)n;
    return TRK_OK;
}

trk_status_t trkd_webpage_load(trkd_webpage_t *p, const char *root, const trkd_pub_log_t *log)
{
    static const trkd_webfile_t files[3] = {{"/", "index.html", "text/html; charset=utf-8", NULL, 0},
                                            {"/app.js", "app.js", "text/javascript; charset=utf-8", NULL, 0},
                                            {"/style.css", "style.css", "text/css; charset=utf-8", NULL, 0}};
    size_t i;

    memcpy(p->files, files, sizeof files);
    for (i = 0; i < sizeof p->files / sizeof p->files[0]; i++)
        if (prv_read_file(log, root, &p->files[i]) != TRK_OK) {
            trkd_webpage_free(p);
            return TRK_E_IO;
        }
    return TRK_OK;
}

const trkd_webfile_t *trkd_webpage_find(const trkd_webpage_t *p, const char *url)
{
    size_t i;

    if (strcmp(url, "/index.html") == 0)
        url = "/";
    for (i = 0; i < sizeof p->files / sizeof p->files[0]; i++)
        if (p->files[i].url != NULL && strcmp(url, p->files[i].url) == 0)
            return &p->files[i];
    return NULL;
}

void trkd_webpage_free(trkd_webpage_t *p)
{
    size_t i;

    for (i = 0; i < sizeof p->files / sizeof p->files[0]; i++) {
        free(p->files[i].data);
        p->files[i].data = NULL;
        p->files[i].len = 0;
    }
}

static int prv_has_index(const char *dir)
{
    char p[PATH_MAX];
    struct stat sb;

    snprintf(p, sizeof p, "%s/index.html", dir);
    return stat(p, &sb) == 0 && S_ISREG(sb.st_mode);
}

int trkd_web_find_root(char *buf, size_t cap)
{
    char exe[PATH_MAX], *slash;
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);

    if (n > 0) {
        exe[n] = '\0';
        slash = strrchr(exe, '/');
        if (slash != NULL) {
            *slash = '\0';
            snprintf(buf, cap, "%s/../share/trackd/www", exe);
            if (prv_has_index(buf))
                return 0;
        }
    }
#ifdef TRKD_WEB_SRC_DIR
    snprintf(buf, cap, "%s", TRKD_WEB_SRC_DIR);
    if (prv_has_index(buf))
        return 0;
#endif
#ifdef TRKD_WEB_INSTALL_DIR
    snprintf(buf, cap, "%s", TRKD_WEB_INSTALL_DIR);
    if (prv_has_index(buf))
        return 0;
#endif
    return -1;
}
