"""Reference data shipped with edacsph (copied from the project's refdata; see SOURCES.md there):
dam-break surge fronts (Koshizuka & Oka 1996; Martin & Moyce 1952)."""
