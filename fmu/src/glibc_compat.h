/* Forced into every translation unit of the Linux x86_64 builds (gcc -include glibc_compat.h),
 * not part of the source FMU's build: glibc 2.29 added new versions of pow, exp, log, exp2 and log2
 * (faster, same results to the last bit in the cases these models meet), and a binary linked
 * against them refuses to load on older systems.  Binding the references to the original
 * GLIBC_2.2.5 versions keeps the FMUs loadable on glibc 2.17-era distributions (RHEL/CentOS 7);
 * every other symbol the FMUs use is at GLIBC_2.2.5 or GLIBC_2.14 (memcpy).  The test suite lists
 * the required versions (tests/fmi/test_portability.py). */
#if defined(__linux__) && defined(__x86_64__) && defined(__GNUC__)
#include <features.h>
#endif
#if defined(__GLIBC__) && defined(__x86_64__) && defined(__GNUC__)
__asm__(".symver pow,pow@GLIBC_2.2.5");
__asm__(".symver exp,exp@GLIBC_2.2.5");
__asm__(".symver log,log@GLIBC_2.2.5");
__asm__(".symver exp2,exp2@GLIBC_2.2.5");
__asm__(".symver log2,log2@GLIBC_2.2.5");
#endif
