// Cites docs/GUIDE.md, "Usage" (a section that exists) and docs/GUIDE.md, "Installation" (one that
// does not), and DESIGN.md (no such file).
int main() { return 0; }
