/* Test shim for wine 8, which lacks bcryptprimitives.dll (Windows 10 and later have it):
 * Rust's standard library draws its random seeds from ProcessPrng there. This stand-in
 * forwards to BCryptGenRandom and is used only when the tests run the win64 build under
 * wine; it is never packaged. */
#include <windows.h>
#include <bcrypt.h>

BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T size) {
    return BCryptGenRandom(NULL, data, (ULONG)size, BCRYPT_USE_SYSTEM_PREFERRED_RNG) == 0;
}
