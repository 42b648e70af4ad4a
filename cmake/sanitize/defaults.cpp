// Runtime defaults of the sanitizer build (EXO_SANITIZE, `make test-sanitize`), linked into every executable of
// that build only; ASAN_OPTIONS, UBSAN_OPTIONS and LSAN_OPTIONS in the environment still add to or override them.

/* every finding fails the process: a leak, a bad access, undefined behaviour */
extern "C" __attribute__((used, visibility("default"))) const char* __asan_default_options() {
  return "detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1";
}

extern "C" __attribute__((used, visibility("default"))) const char* __ubsan_default_options() {
  return "print_stacktrace=1:halt_on_error=1";
}

/* quiet about the suppressions used: tests read the output of the executables they start */
extern "C" __attribute__((used, visibility("default"))) const char* __lsan_default_options() {
  return "print_suppressions=0";
}

/* what the prebuilt, uninstrumented libraries keep until exit; never a leak of our own code. libOSMesa: the
   framebuffer OSMesaMakeCurrent creates for each size stays allocated after OSMesaDestroyContext, even when the
   context is released first (checked: 480 bytes per process, every RendererTest) */
extern "C" __attribute__((used, visibility("default"))) const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\n";
}
