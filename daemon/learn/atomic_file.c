/* Crash-safe replacement of a file: temp + fsync + link to .prev + rename + fsync(dir). */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include "relearn.h"

static int prv_write_all(int fd, const void *data, size_t len)
{
    const unsigned char *p = data;
    while (len) {
        ssize_t n = write(fd, p, len);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        p += n;
        len -= (size_t)n;
    }
    return 0;
}

static void prv_fsync_dir_of(const char *path)
{
    char dir[PATH_MAX];
    const char *slash = strrchr(path, '/');
    int fd;
    if (!slash) {
        strcpy(dir, ".");
    } else {
        size_t n = (size_t)(slash - path);
        if (n == 0)
            n = 1;
        if (n >= sizeof dir)
            return;
        memcpy(dir, path, n);
        dir[n] = 0;
    }
    fd = open(dir, O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
}

trk_status_t trkd_write_file_atomic(const char *path, const void *data, size_t len)
{
    char tmp[PATH_MAX], prev[PATH_MAX];
    int fd, e;
    if (!path || (!data && len))
        return TRK_E_ARG;
    if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp ||
        snprintf(prev, sizeof prev, "%s.prev", path) >= (int)sizeof prev)
        return TRK_E_ARG;
    fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0)
        return TRK_E_IO;
    if (prv_write_all(fd, data, len) != 0 || fsync(fd) != 0) {
        e = errno;
        close(fd);
        unlink(tmp);
        errno = e;
        return TRK_E_IO;
    }
    if (close(fd) != 0) {
        e = errno;
        unlink(tmp);
        errno = e;
        return TRK_E_IO;
    }
    /* Keep the old file as .prev without ever removing `path` itself. */
    if (access(path, F_OK) == 0) {
        if (unlink(prev) != 0 && errno != ENOENT) {
            e = errno;
            unlink(tmp);
            errno = e;
            return TRK_E_IO;
        }
        if (link(path, prev) != 0) {
            e = errno;
            unlink(tmp);
            errno = e;
            return TRK_E_IO;
        }
    }
    if (rename(tmp, path) != 0) {
        e = errno;
        unlink(tmp);
        errno = e;
        return TRK_E_IO;
    }
    prv_fsync_dir_of(path);
    return TRK_OK;
}
