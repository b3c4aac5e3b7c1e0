"""The printed bridge chart: the one-page operating sheet as PDF and HTML (render), its CLI and its
HTTP routes. Nothing is imported here so that `safespeed` sub-commands do not pay for WeasyPrint."""
