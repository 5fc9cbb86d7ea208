/* probe_main.c - the main of the footprint links (mk/footprint.mk): does
 * nothing; the functions measured are kept with -Wl,--require-defined. */
int main(void);
int main(void) { return 0; }
