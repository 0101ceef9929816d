/* Links libtrack and checks that its ABI answers: prints one status string. */
#include <stdio.h>
#include <string.h>
#include "trk/status.h"

int main(void)
{
    const char *s = trk_status_str(TRK_E_CHECKSUM);
    printf("libtrack says: %s\n", s);
    return strcmp(s, "checksum mismatch") == 0 ? 0 : 1;
}
