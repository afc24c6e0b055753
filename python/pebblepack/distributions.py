"""Size distributions as Python objects: each is the ``[particles]`` section of a config.

``pebblepack.pack({"container": pebblepack.Cylinder(24.45e-3, 46.3e-3),
"particles": pebblepack.Binary(diameter=3e-3, size_ratio=3, large_volume_fraction=0.7,
count=5000)})`` packs as the config with those keys does. Every check and every message is the
config reader's (docs/size_distributions.md names the keys and rules); ``diameters()`` draws
the diameters exactly as ``pebblepack pack`` does for the same seed.
"""

__all__ = ["SizeDistribution", "Mono", "Binary", "Discrete", "Uniform", "Normal", "Lognormal",
           "Sieve", "FromFile"]


class SizeDistribution:
    """A ``[particles]`` section: the distribution's keys plus ``count`` or ``packing_fraction``."""

    kind = None

    def __init__(self, count=None, packing_fraction=None, **keys):
        self.keys = {"distribution": self.kind}
        self.keys.update({k: v for k, v in keys.items() if v is not None})
        if count is not None:
            self.keys["count"] = count
        if packing_fraction is not None:
            self.keys["packing_fraction"] = packing_fraction

    def section(self):
        """The ``[particles]`` keys as a dict."""
        return dict(self.keys)

    def diameters(self, count=None, seed=1, container=None):
        """The diameters ``pack`` would use with ``jodrey_tory.seed = seed`` (a numpy array).

        ``count`` overrides the count; ``container`` (needed with ``packing_fraction``) is a
        container object or a ``[container]`` dict. Raises ValueError as the config reader does.
        """
        from . import _config_text, _load_core
        particles = self.section()
        if count is not None:
            particles["count"] = count
        config = {"container": container if container is not None else {"shape": "periodic_box"},
                  "particles": particles, "jodrey_tory": {"seed": seed}}
        return _load_core().config_diameters(_config_text(config), "<distribution>", [])

    def __repr__(self):
        keys = ", ".join(f"{k}={v!r}" for k, v in self.keys.items() if k != "distribution")
        return f"{type(self).__name__}({keys})"


class Mono(SizeDistribution):
    """Equal spheres of ``diameter``."""

    kind = "mono"

    def __init__(self, diameter, count=None, packing_fraction=None):
        super().__init__(count, packing_fraction, diameter=diameter)


class Binary(SizeDistribution):
    """Two sizes: ``diameters=[d_L, d_S]`` with ``volume_fractions``, or the paper's
    ``diameter`` (d_L), ``size_ratio`` (r_L / r_S) and ``large_volume_fraction`` (phi_L)."""

    kind = "binary"

    def __init__(self, diameters=None, volume_fractions=None, diameter=None, size_ratio=None,
                 large_volume_fraction=None, count=None, packing_fraction=None):
        super().__init__(count, packing_fraction, diameters=diameters,
                         volume_fractions=volume_fractions, diameter=diameter,
                         size_ratio=size_ratio, large_volume_fraction=large_volume_fraction)


class Discrete(SizeDistribution):
    """Size classes ``diameters`` with ``volume_fractions`` or ``number_fractions``."""

    kind = "discrete"

    def __init__(self, diameters, volume_fractions=None, number_fractions=None, count=None,
                 packing_fraction=None):
        super().__init__(count, packing_fraction, diameters=diameters,
                         volume_fractions=volume_fractions, number_fractions=number_fractions)


class Uniform(SizeDistribution):
    """Diameters uniform in [``min_diameter``, ``max_diameter``]."""

    kind = "uniform"

    def __init__(self, min_diameter, max_diameter, count=None, packing_fraction=None):
        super().__init__(count, packing_fraction, min_diameter=min_diameter,
                         max_diameter=max_diameter)


class Normal(SizeDistribution):
    """Normal diameters (``mean_diameter``, ``std_diameter``), truncated to the limits given."""

    kind = "normal"

    def __init__(self, mean_diameter, std_diameter, min_diameter=None, max_diameter=None,
                 count=None, packing_fraction=None):
        super().__init__(count, packing_fraction, mean_diameter=mean_diameter,
                         std_diameter=std_diameter, min_diameter=min_diameter,
                         max_diameter=max_diameter)


class Lognormal(Normal):
    """Lognormal diameters of mean ``mean_diameter`` and standard deviation ``std_diameter``."""

    kind = "lognormal"


class Sieve(SizeDistribution):
    """Diameters from a sieve table (CSV of cumulative mass fraction passing against diameter)."""

    kind = "sieve"

    def __init__(self, sieve_file, count=None, packing_fraction=None):
        super().__init__(count, packing_fraction, sieve_file=sieve_file)


class FromFile(SizeDistribution):
    """The diameters listed in ``diameters_file`` (one per line, or CSV with a diameter column)."""

    kind = "file"

    def __init__(self, diameters_file):
        super().__init__(None, None, diameters_file=diameters_file)
