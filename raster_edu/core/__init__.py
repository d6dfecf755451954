"""The machinery every layer uses: the kernel decorators and the thread pool, the kernel cache,
atomic image output, and the list of deliberate mistakes. Imports nothing else of the package."""
