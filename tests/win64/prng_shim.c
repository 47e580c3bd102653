/* TEST-ONLY shim: a bcryptprimitives.dll that exports ProcessPrng.
 *
 * Why it exists: Rust's std (1.78 and later) on Windows gets its random
 * bytes (HashMap seeds) from ProcessPrng in bcryptprimitives.dll and imports
 * it at load time, so MRBDHalfCar.dll lists bcryptprimitives.dll in its import
 * table. Real Windows 10/11 ship that export. Wine 8.0 (Debian 12) ships no
 * bcryptprimitives.dll at all (ProcessPrng arrived in Wine 9.x), so without
 * this shim LoadLibrary of the FMU fails with ERROR_MOD_NOT_FOUND (126) and
 * the win64 binary cannot be exercised under Wine.
 *
 * run_wine_test.sh builds it with x86_64-w64-mingw32-gcc into the directory
 * of the driver .exe (the application directory is searched first for a
 * DLL's dependencies) and runs Wine with WINEDLLOVERRIDES=bcryptprimitives=n,b
 * so this native DLL is preferred over any builtin. It is never shipped in
 * the FMU.
 *
 * ProcessPrng is documented as always returning TRUE; it forwards to
 * BCryptGenRandom with the system-preferred RNG. */
#include <windows.h>
#include <bcrypt.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len) {
    while (len > 0) {
        ULONG chunk = len > 0x10000000u ? 0x10000000u : (ULONG)len;
        if (!BCRYPT_SUCCESS(BCryptGenRandom(NULL, data, chunk, BCRYPT_USE_SYSTEM_PREFERRED_RNG))) return FALSE;
        data += chunk;
        len -= chunk;
    }
    return TRUE;
}

BOOL WINAPI DllMain(HINSTANCE instance, DWORD reason, LPVOID reserved) {
    (void)instance; (void)reason; (void)reserved;
    return TRUE;
}
