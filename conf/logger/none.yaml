# No logger: metrics only on the console.
