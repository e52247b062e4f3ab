/* The host side of the harness: lines to stdout. */
#include <stdint.h>
#include <stdio.h>

int harness_main(void);

void emit(const char *line)
{
    fputs(line, stdout);
    fputc('\n', stdout);
}

uint32_t platform_clock(void)
{
    return 0;
}

int main(void)
{
    return harness_main();
}
