"""The team's float profile at the station (issue 21): the file format and its checks (document.py),
venue presets (venues.py), the profile the station expects and the one each mission flew with
(store.py), and the station's side of CONFIG_GET / apply / factory reset / the GO check (service.py)."""
