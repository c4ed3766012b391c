# app: the Station (Qt-free) and the executables ebba (CLI) and ebba-station (GUI).
