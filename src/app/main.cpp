#include <cstdio>
int main() { std::puts("onion " ONION_VERSION); return 0; }
