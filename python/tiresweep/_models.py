"""The two models, [Ring][tiresweep.Ring] and [Plate][tiresweep.Plate],
and what they share (`_Model`: parameters, parameter file, pickling, model
updating, contact Green's functions)."""

from __future__ import annotations

import os
from collections.abc import Mapping as _MappingABC
from typing import Any, Dict, Iterable, List, Optional, Tuple, Union

import numpy as np

from . import _tiresweep as _native
from ._args import Params, _opt_number, _opts, _real_array, _whole_numbers
from ._docs import fill, public
from ._measured import _FrfArg, _frf_target, _ModesArg, _modes_target
from ._results import ContactGreen, FitResult, LineMap, LoadedModes, Modes, SurfaceMap, TruncationStudy


class _Model:
    _kind = ""

    def __init__(self, params: Params = None):
        if params is None:
            self._config = _native._Config.reference()
        elif isinstance(params, _MappingABC):
            self._config = _native._Config.from_params(self._kind, dict(params))
        elif isinstance(params, (str, os.PathLike)):
            self._config = _native._Config.from_file(os.fspath(params))
        else:
            raise TypeError(
                f"params must be None, a dict of {self._kind} parameters or the path of a "
                f"parameter file, not {type(params).__name__}"
            )

    @property
    def params(self) -> Dict[str, Any]:
        """This model's parameters: the `[ring]` or `[plate]` table, as a dict.

        A new dict at each access (changing it does not change the model):
        parameter-file key to value, in SI units, the unit in the key's name
        (`p0_pa` in Pa, `rho_h_kg_m2` in kg/m², `d_nm` in N m, loss factors
        `eta_*` dimensionless; [default_toml][tiresweep.default_toml] gives
        every key with its unit).
        """
        return self._config.params(self._kind)

    @property
    def source(self) -> str:
        """Where the parameters came from, in words.

        `"built-in reference tire"`, `"Python dict over the built-in
        reference tire"`, the path of the parameter file, or for the model
        of a [FitResult][tiresweep.FitResult] `"fitted by tiresweep fit
        from ..."`.
        """
        return self._config.source

    def to_toml(self) -> str:
        """The whole parameter set as the text of a parameter file (TOML).

        Every table of the set, not only this model's (the other model's
        parameters, `[sweep]`, `[truncation]`, `[points]`, ...), each value
        in shortest round-trip form: written to a file, it reads back as
        exactly this set (`Ring(path)`). Pickling and copying go through
        this text.

        Returns
        -------
        str
            The parameter file, SI units (the units of the keys as in
            [default_toml][tiresweep.default_toml]).
        """
        return self._config.to_toml()

    def __repr__(self) -> str:
        # The parameters that differ from the reference tire's, then where
        # the set came from.
        reference = _native._Config.reference().params(self._kind)
        changed = ", ".join(
            f"{k}={v!r}" for k, v in self.params.items() if reference.get(k) != v
        )
        return f"{type(self).__name__}({changed + '; ' if changed else ''}{self.source})"

    # Pickling and copying go through the parameter file's text, exact for
    # every f64 (shortest round-trip digits): a model crosses to Dask,
    # joblib or a process pool as itself.
    def __getstate__(self) -> Dict[str, str]:
        return {"toml": self.to_toml(), "source": self.source}

    def __setstate__(self, state: Dict[str, str]) -> None:
        self._config = _native._Config.from_toml(state["toml"], state["source"])

    def __eq__(self, other: object) -> bool:
        """Equal when of one kind with the same whole parameter set."""
        return type(self) is type(other) and self.to_toml() == other.to_toml()  # type: ignore[attr-defined]

    def __hash__(self) -> int:
        return hash((type(self).__name__, self.to_toml()))

    def fit(
        self,
        measured_modes: _ModesArg = None,
        measured_frf: _FrfArg = None,
        free: Union[None, str, Iterable[str]] = None,
        fmin_hz: Optional[float] = None,
        fmax_hz: Optional[float] = None,
        starts: Optional[int] = None,
        noise: bool = False,
        profile: Optional[bool] = None,
    ) -> "FitResult":
        """Fit this model's parameters to measured modes, a measured FRF or both.

        Model updating as `tiresweep fit --model ring|plate` does it,
        starting from this model's values, within the bounds of the
        parameter file's `[fit.bounds]` (documentation: Model, §8 Model
        updating).

        Parameters
        ----------
        measured_modes : path, pandas.DataFrame, Modes or mapping, optional
            A modal table: the path of a CSV file, or its columns as a
            `pandas.DataFrame`, a [Modes][tiresweep.Modes] (from
            [read_modal_table][tiresweep.read_modal_table]) or a mapping of
            column name to array. Columns: `circ_order`, optional
            `trans_order`, `freq_hz` (Hz) and one damping column,
            `loss_factor`, `loss_factor_pct`, `damping_ratio` or
            `damping_ratio_pct` (dimensionless or percent); any other
            column is refused by name (but `branch`, a
            [Modes][tiresweep.Modes] column), since a misspelt one would
            change the fit. Orders may be floats with whole values. For the
            ring a row is the flexural mode of order n, and a ring's own
            [Modes][tiresweep.Modes] give their flexural rows. Arrays are
            read by the same reader as the file, so a frame fits exactly
            like the CSV it came from; an error's line 2 is the first row.
        measured_frf : path, MeasuredFrf, tuple or mapping, optional
            A measured FRF: a path as `--measured-frf` takes it (CSV or
            UFF 58, with a UFF selection `FILE#K` or
            `FILE@resp:dir,ref:dir`), a [MeasuredFrf][tiresweep.MeasuredFrf]
            (from [read_measured_frf][tiresweep.read_measured_frf]), a tuple
            `(freq_hz, mobility)` or a mapping with `freq_hz`, `mobility`
            and optionally `coherence`. Frequencies in Hz, mobility in
            m/(N s), time dependence e^{+iωt}.
        free : str or iterable of str, optional
            The free parameters by their parameter-file keys (a list, or
            one comma-separated string). Default: the command line's set
            for the model and the target.
        fmin_hz, fmax_hz : float, optional
            The FRF band fitted, Hz (default: the bins above 0 Hz). Only
            with `measured_frf`.
        starts : int, optional
            Levenberg-Marquardt runs from spread starts (default 24 for a
            modal table, more with an FRF, as on the command line).
        noise : bool, default False
            The residual scales (1 % in frequency, 1 point in loss factor,
            0.05 per FRF bin) are the measurement's known noise, so standard
            errors use them as they are instead of the residuals' spread.
        profile : bool, optional
            Profile-likelihood 95 % intervals for every free parameter.
            Default: on for a modal table alone (milliseconds), off with an
            FRF.

        Returns
        -------
        FitResult
            Fitted values, standard errors, intervals, verdicts, per-mode
            residuals and the fitted model (`result.model`); see
            [FitResult][tiresweep.FitResult].

        Raises
        ------
        FileNotFoundError
            A file that does not exist.
        ValueError
            A bad target, key or bound, with the library's message naming
            it.
        TypeError
            A `measured_modes` or `measured_frf` of another type, or
            columns that are not numbers.

        Notes
        -----
        The GIL is released while the fit runs.
        """
        fmin_hz = _opt_number(fmin_hz, "fmin_hz")
        fmax_hz = _opt_number(fmax_hz, "fmax_hz")
        if starts is not None:
            starts = _whole_numbers([starts], "starts")[0]
        for name, flag in (("noise", noise), ("profile", profile)):
            if flag is not None and not isinstance(flag, (bool, np.bool_)):
                raise TypeError(f"{name} must be True or False, not {flag!r}")
        free_keys: Optional[List[str]]
        if isinstance(free, str):
            free_keys = [k for k in free.split(",")]
        elif free is None:
            free_keys = None
        else:
            free_keys = [str(k) for k in free]
        data = self._config.fit(
            self._kind,
            _modes_target(measured_modes),
            _frf_target(measured_frf),
            free_keys,
            fmin_hz,
            fmax_hz,
            starts,
            bool(noise),
            None if profile is None else bool(profile),
            None,
        )
        return FitResult(self, data)

    def contact_green(self, freq_hz: Any, **options: Any) -> "ContactGreen":
        """The contact Green's functions: receptances between the contact patch's cells.

        The free tire's radial receptance `H = Y / (iω)` (m/N) between every
        pair of cells of the patch of the parameter file's `[contact]` table
        (documentation: Model, §10 The loaded tire), at every frequency, as
        `tiresweep contact` writes it: the input of a time-domain
        tire/road contact model. On the plate `H` depends on the
        circumferential separation only, so the distinct separations are
        summed once per pair of transverse positions.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies, Hz, 1-D (a scalar is one bin), each finite and
            `>= 0` (0 gives the static flexibility).
        **options
            The model's truncation options, as `mobility` takes them
            (`n_max`, `pressure` on the ring; `m_max`, `n_max` on the plate;
            `speed_km_h`, `hoop_fraction`: the ground-frame receptances of
            the rolling tire).

        Returns
        -------
        ContactGreen
            `h` (complex128, `[cells, cells, bins]`), `freq_hz`, the cell
            centres and their area.

        Raises
        ------
        ValueError
            A bad option or `[contact]` value, the message naming it, or
            `freq_hz` of more than one dimension.
        MemoryError
            More cells × cells × bins than this machine's memory budget.

        Examples
        --------
        >>> g = tiresweep.Plate().contact_green([100.0, 500.0], m_max="inf")
        >>> g.h.shape
        (80, 80, 2)
        """
        f = _real_array(freq_hz, "freq_hz")
        if f.ndim > 1:
            raise ValueError(f"freq_hz must be one-dimensional (the bins of h's last axis), not of shape {f.shape}")
        f = f.reshape(-1)
        return ContactGreen(self._kind, self._config.contact_green(self._kind, f, _opts(**options)))

    def _mobility(self, freq_hz: Any, opts: Dict[str, Any], backend: str, precision: str) -> np.ndarray:
        f = _real_array(freq_hz, "freq_hz")
        y = self._config.mobility(self._kind, f.reshape(-1), opts, backend, precision)
        return y.reshape(f.shape)


@public
class Ring(_Model):
    """The 2D ring on an elastic foundation.

    The belt is a thin circular ring, the sidewalls a foundation of radial
    and tangential springs, and the inflation pressure acts on the ring
    (documentation: Model, §3 Ring on an elastic foundation). The model has
    no coordinate across the tread, so it holds while the tread moves as one
    across its width, up to about 400 Hz. Each circumferential order n has
    two branches, two terms of the modal sum.

    Each option of the methods (`n_max`, `pressure`, `drive_deg`,
    `resp_deg`) defaults to the parameter file's value, else the reference
    tire's: n = 0..100, the prestress form of the pressure, the force at
    270 degrees and the response at the force.

    Parameters
    ----------
    params : None, mapping or path, optional
        `None` (the default): the reference tire (documentation: Model, §4
        Reference tire). A dict (any mapping) of ring parameters replacing
        the reference's, `{"p0_pa": 2.2e5}`: keys as in the `[ring]` table
        of [default_toml][tiresweep.default_toml], values in the units the
        keys name (m, kg/m², N m, N/m, Pa, N/m³; loss factors
        dimensionless). Or the path (str or os.PathLike) of a parameter file
        (TOML), whose `[truncation]` and `[points]` tables also give the
        defaults of the ring's options.

    Attributes
    ----------
    params : dict of str to float
        The ring's parameters, the `[ring]` table, a new dict at each access.
    {{attributes.source}}

    Raises
    ------
    ValueError
        An unknown key or a bad value, the message naming the parameter
        (``parameter `ring.p0_pa` = -1: must be a finite number >= 0``); a
        malformed parameter file, naming its line and key; an unstable ring.
    {{raises.params_file}}
    {{raises.params_type}}

    Notes
    -----
    Besides the methods below, a ring has those common to both models:
    `fit(...)`, model updating against measured modes or a measured FRF,
    which returns a [FitResult][tiresweep.FitResult] (see
    `help(tiresweep.Ring.fit)`), and `to_toml()`, the whole parameter set as
    the text of a parameter file.

    {{notes.models_compare}}

    Examples
    --------
    >>> ring = tiresweep.Ring({"p0_pa": 2.2e5})  # 2.2 bar
    >>> ring
    Ring(p0_pa=220000.0; Python dict over the built-in reference tire)
    >>> ring.mobility([100.0, 200.0], n_max=50)  # m/(N s)
    array([0.00039408+0.00351528j, 0.00546431-0.00249368j])
    """

    _kind = "ring"

    @fill
    def modes(
        self,
        fmax_hz: Optional[float] = None,
        *,
        n_max: Union[int, float, str, None] = None,
        pressure: Optional[str] = None,
        loaded: Optional[bool] = None,
    ) -> Modes:
        """Natural frequencies and loss factors of the ring's modes.

        As `tiresweep modes` lists them: both branches of every circumferential order n = 0..`n_max` with a
        natural frequency up to `fmax_hz`, sorted by frequency.

        Parameters
        ----------
        {{fmax_hz.modes}}
        {{ring.n_max.modes}}
        {{pressure}}
        {{loaded.modes}}

        Returns
        -------
        Modes
            One row per mode: `circ_order` n, `trans_order` 0, `branch`
            (`"flexural"`, `"extensional"`, `"rotation"` or `"breathing"`),
            `freq_hz` (Hz) and `loss_factor` (dimensionless).

        Raises
        ------
        {{raises.modes}}

        Examples
        --------
        >>> tiresweep.Ring().modes(200)
        Modes(ring, 4 modes, freq_hz=[127.2, 142.3, 162.9, 188.2])
        """
        d = self._config.modes("ring", fmax_hz, _opts(n_max=n_max, pressure=pressure, loaded=loaded))
        return LoadedModes("ring", d) if "member" in d else Modes("ring", d)

    @fill
    def mobility(
        self,
        freq_hz: Any,
        *,
        n_max: Union[int, float, str, None] = None,
        pressure: Optional[str] = None,
        drive_deg: Optional[float] = None,
        resp_deg: Optional[float] = None,
        backend: str = "auto",
        precision: str = "f32",
        speed_km_h: Optional[float] = None,
        hoop_fraction: Optional[float] = None,
        sensor: Optional[str] = None,
        loaded: Optional[bool] = None,
    ) -> np.ndarray:
        """Radial mobility `Y = v/F` of the ring, m/(N s), at frequencies in Hz.

        The point mobility (response at the force) or, with `resp_deg`, the
        transfer mobility between two angles, from the modal sum over n =
        0..`n_max` or, with `n_max=inf`, from its closed form.

        Parameters
        ----------
        {{freq_hz}}
        {{ring.n_max}}
        {{pressure}}
        {{drive_deg}}
        {{resp_deg}}
        {{backend}}
        {{precision}}
        {{speed_km_h}}
        {{hoop_fraction}}
        {{sensor}}
        {{loaded}}

        Returns
        -------
        {{returns.mobility}}

        Raises
        ------
        ValueError
            A bad option or frequency, the message naming it; `backend="gpu"`
            with `n_max=inf` (the closed form runs on the CPU only); a result
            that is not finite, naming the bin.
        {{raises.gpu}}
        {{raises.memory.problem}}
        {{raises.freq_hz_type}}

        Notes
        -----
        {{notes.gil_sum}}

        Examples
        --------
        >>> ring = tiresweep.Ring({"p0_pa": 2.2e5})
        >>> ring.mobility([100.0, 200.0], n_max=50)  # m/(N s)
        array([0.00039408+0.00351528j, 0.00546431-0.00249368j])
        >>> ring.mobility([100.0, 200.0], n_max="inf")  # every n, closed form
        array([0.00039503+0.00351856j, 0.00546621-0.00248713j])
        """
        opts = _opts(
            n_max=n_max,
            pressure=pressure,
            drive_deg=drive_deg,
            resp_deg=resp_deg,
            speed_km_h=speed_km_h,
            hoop_fraction=hoop_fraction,
            sensor=sensor,
            loaded=loaded,
        )
        return self._mobility(freq_hz, opts, backend, precision)

    @fill
    def modal_set(
        self,
        *,
        n_max: Union[int, str, None] = None,
        pressure: Optional[str] = None,
        drive_deg: Optional[float] = None,
        resp_deg: Optional[float] = None,
    ) -> Tuple[np.ndarray, np.ndarray]:
        """The ring's modal set: the poles and residues of a finite truncation.

        Two terms per circumferential order n = 0..`n_max`, n-major, the
        lower branch first (terms `2n` and `2n + 1`), so that
        `modal_mobility(poles, residues, 2πf)` (see
        [modal_mobility][tiresweep.modal_mobility]) is `mobility(f)` (see
        [Ring.mobility][tiresweep.Ring.mobility]) with the same options
        (documentation: Model, §1 Conventions and the common modal form).

        Parameters
        ----------
        {{ring.n_max.modal_set}}
        {{pressure}}
        {{drive_deg}}
        {{resp_deg}}

        Returns
        -------
        poles : numpy.ndarray
            `Λ_r = ω_r² (1 + iη_r)`, rad²/s², complex128 of length
            `2 (n_max + 1)`.
        residues : numpy.ndarray
            `R_r`, 1/kg, complex128 of the same length.

        Raises
        ------
        ValueError
            A bad option, the message naming it; `n_max=inf` (a modal set is a
            finite truncation).
        {{raises.memory.set}}

        Examples
        --------
        >>> poles, residues = tiresweep.Ring().modal_set(n_max=3)
        >>> poles.shape, residues.dtype
        ((8,), dtype('complex128'))
        """
        opts = _opts(n_max=n_max, pressure=pressure, drive_deg=drive_deg, resp_deg=resp_deg)
        return self._config.modal_set("ring", opts)

    @fill
    def line_map(
        self,
        freq_hz: Any,
        *,
        nx: int = 1024,
        n_max: Union[int, float, str, None] = None,
        pressure: Optional[str] = None,
        drive_deg: Optional[float] = None,
        backend: str = "auto",
        precision: str = "f32",
    ) -> LineMap:
        """The ring's mobility around the circumference, and its transform over n.

        For every frequency, the transfer mobility from the force at
        `drive_deg` to the responses at `θ_j = 2π j / nx`, j = 0..nx − 1, and its
        transform over the circumferential order, as
        `tiresweep map line --model ring` computes them.

        Parameters
        ----------
        {{freq_hz.line}}
        {{nx.line}}
        {{ring.n_max}}
        {{pressure}}
        {{drive_deg}}
        {{backend}}
        {{precision}}

        Returns
        -------
        LineMap
            `y` and `k`, `[bins, nx]`, m/(N s); `position` θ_j in rad
            (`theta_rad`), `wavenumber` the order n (`order`); see
            [LineMap][tiresweep.LineMap].

        Raises
        ------
        ValueError
            A bad option, frequency or `nx`, the message naming it;
            `backend="gpu"` with `n_max=inf`; a line that is not finite, naming
            the bin; on the GPU, `precision="f64"` on an adapter that has
            `SHADER_F64` (the grouped sums of a map run in f32 only there).
        {{raises.gpu}}
        {{raises.memory.map}}
        {{raises.freq_hz_type}}

        Notes
        -----
        {{notes.gil_map}}
        """
        f = _real_array(freq_hz, "freq_hz").reshape(-1)
        opts = _opts(n_max=n_max, pressure=pressure, drive_deg=drive_deg)
        return LineMap("ring", self._config.line_map("ring", f, None, nx, opts, backend, precision))

    def describe(self, **options: Any) -> Dict[str, str]:
        """The metadata of the problem a call with `options` builds.

        The model, its truncation, the drive, the response and the
        parameters, in words, as the `#` lines of the command line's CSV
        files hold them.

        Parameters
        ----------
        **options
            The options of [Ring.mobility][tiresweep.Ring.mobility]: `n_max`,
            `pressure`, `drive_deg` (degrees) and `resp_deg` (degrees); each
            defaults as there. `backend` and `precision` are not taken.

        Returns
        -------
        dict of str to str
            `model`, `truncation`, `drive`, `response` and `params`, in words
            (angles in degrees, parameters in the units their keys name).

        Raises
        ------
        ValueError
            An option that is not one of the ring's, or a bad value.

        Examples
        --------
        >>> tiresweep.Ring().describe(n_max=50)["truncation"]
        'n = 0..50, two branches per n, 102 terms, pressure form prestress'
        """
        return dict(self._config.describe("ring", _opts(**options)))


@public
class Plate(_Model):
    """The 3D orthotropic plate under tension on a Winkler foundation.

    The belt unrolled into a thin orthotropic plate, periodic around the
    circumference (length `l_x`) and simply supported across the tread (width
    `l_y`), tensioned by the inflation pressure and resting on a Winkler
    foundation (documentation: Model, §2 Orthotropic plate under tension on a
    Winkler foundation). It has circumferential orders m and transverse
    orders n and holds over the whole band; far above its first resonances
    it tends to the infinite plate
    ([infinite_mobility][tiresweep.Plate.infinite_mobility]).

    Each option of the methods (`m_max`, `n_max`, `n_tol`, `basis`,
    `drive`, `resp`) defaults to the parameter file's value, else the
    reference tire's: m = 0..1000, n = 1..40, the full basis, the force at
    `(0, l_y/2)` and the response at the force.

    Parameters
    ----------
    params : None, mapping or path, optional
        `None` (the default): the reference tire (documentation: Model, §4
        Reference tire). A dict (any mapping) of plate parameters replacing
        the reference's, `{"rho_h_kg_m2": 12.0}`: keys as in the `[plate]`
        table of [default_toml][tiresweep.default_toml], values in the units
        the keys name (m, kg/m², N/m, N m, N/m³; loss factors
        dimensionless). Or the path (str or os.PathLike) of a parameter file
        (TOML), whose `[truncation]` and `[points]` tables also give the
        defaults of the plate's options.

    Attributes
    ----------
    params : dict of str to float
        The plate's parameters, the `[plate]` table, a new dict at each
        access.
    {{attributes.source}}

    Raises
    ------
    ValueError
        An unknown key or a bad value, the message naming the parameter
        (``parameter `plate.rho_h_kg_m2` = -1: must be a finite number >
        0``); a malformed parameter file, naming its line and key.
    {{raises.params_file}}
    {{raises.params_type}}

    Notes
    -----
    Besides the methods below, a plate has those common to both models:
    `fit(...)`, model updating against measured modes or a measured FRF,
    which returns a [FitResult][tiresweep.FitResult] (see
    `help(tiresweep.Plate.fit)`), and `to_toml()`, the whole parameter set
    as the text of a parameter file.

    {{notes.models_compare}}

    Examples
    --------
    >>> plate = tiresweep.Plate()  # the reference tire
    >>> plate.mobility([100.0, 1000.0])  # point mobility at the belt centre, m/(N s)
    array([0.00080975+0.0060431j , 0.01018712-0.00134224j])
    >>> plate.mobility([100.0, 1000.0], m_max="inf", n_max="inf")  # converged
    array([0.00080987+0.00604459j, 0.01018831-0.00132737j])
    """

    _kind = "plate"

    @fill
    def modes(
        self,
        fmax_hz: Optional[float] = None,
        *,
        m_max: Union[int, float, str, None] = None,
        n_max: Optional[int] = None,
        loaded: Optional[bool] = None,
    ) -> Modes:
        """Natural frequencies and loss factors of the plate's modes.

        As `tiresweep modes` lists them: every (m, n) of the truncation with a natural frequency up to
        `fmax_hz`, sorted by frequency.

        Parameters
        ----------
        {{fmax_hz.modes}}
        {{plate.m_max.modes}}
        {{plate.n_max}}
        {{loaded.modes}}

        Returns
        -------
        Modes
            One row per mode: `circ_order` m, `trans_order` n, `branch` `"-"`,
            `freq_hz` (Hz) and `loss_factor` (dimensionless).

        Raises
        ------
        {{raises.modes}}

        Examples
        --------
        >>> tiresweep.Plate().modes(200)
        Modes(plate, 4 modes, freq_hz=[136.5, 143.5, 162.9, 191.3])
        """
        d = self._config.modes("plate", fmax_hz, _opts(m_max=m_max, n_max=n_max, loaded=loaded))
        return LoadedModes("plate", d) if "member" in d else Modes("plate", d)

    @fill
    def mobility(
        self,
        freq_hz: Any,
        *,
        m_max: Union[int, float, str, None] = None,
        n_max: Union[int, float, str, None] = None,
        basis: Optional[str] = None,
        drive: Optional[Tuple[float, float]] = None,
        resp: Optional[Tuple[float, float]] = None,
        backend: str = "auto",
        precision: str = "f32",
        n_tol: Optional[float] = None,
        speed_km_h: Optional[float] = None,
        hoop_fraction: Optional[float] = None,
        sensor: Optional[str] = None,
        loaded: Optional[bool] = None,
    ) -> np.ndarray:
        """Radial point or transfer mobility `Y = v/F` of the plate, m/(N s).

        The mobility from the force at `drive` to the response at `resp`, from
        the modal sum over m = 0..`m_max`, n = 1..`n_max`; with `m_max=inf`,
        from the closed form in m (on the CPU in f64), and with `m_max=inf` and
        `n_max=inf` as well, converged in n: the transverse orders are summed
        until the estimated tail is below `n_tol` (default 1e-6) of each bin's
        condition scale `ω Σ_n |term_n|`.

        Parameters
        ----------
        {{freq_hz}}
        {{plate.m_max}}
        {{plate.n_max.mobility}}
        {{basis}}
        {{drive}}
        {{resp}}
        {{backend}}
        {{precision}}
        n_tol : float, optional
            With `m_max=inf` and `n_max=inf`: the tolerance of the tail in n, a
            fraction (dimensionless, 1e-9 to 0.1) of each bin's condition scale
            `ω Σ_n |term_n|` (default: the parameter file's, 1e-6); at speed
            a finite `n_max` is needed.
        {{speed_km_h}}
        {{hoop_fraction}}
        {{sensor}}
        {{loaded}}

        Returns
        -------
        {{returns.mobility}}

        Raises
        ------
        ValueError
            A bad option or frequency, the message naming it; `n_max=inf`
            without `m_max=inf`; `backend="gpu"` with `m_max=inf` (the closed
            form runs on the CPU only); a result that is not finite, naming the
            bin.
        {{raises.gpu}}
        {{raises.memory.problem}}
        {{raises.freq_hz_type}}

        Notes
        -----
        {{notes.gil_sum}}

        Examples
        --------
        >>> plate = tiresweep.Plate()
        >>> plate.mobility([100.0, 1000.0])  # m = 0..1000, n = 1..40
        array([0.00080975+0.0060431j , 0.01018712-0.00134224j])
        >>> plate.mobility([100.0, 1000.0], drive=(0.0, 0.05), resp=(0.2, 0.05))
        array([0.00012078+0.00068206j, 0.00053522+0.00271794j])
        """
        opts = _opts(
            m_max=m_max,
            n_max=n_max,
            basis=basis,
            drive=drive,
            resp=resp,
            n_tol=n_tol,
            speed_km_h=speed_km_h,
            hoop_fraction=hoop_fraction,
            sensor=sensor,
            loaded=loaded,
        )
        return self._mobility(freq_hz, opts, backend, precision)

    @fill
    def modal_set(
        self,
        *,
        m_max: Union[int, str, None] = None,
        n_max: Optional[int] = None,
        basis: Optional[str] = None,
        drive: Optional[Tuple[float, float]] = None,
        resp: Optional[Tuple[float, float]] = None,
    ) -> Tuple[np.ndarray, np.ndarray]:
        """The plate's modal set: the poles and residues of a finite truncation.

        `(m_max + 1) n_max` terms, n-major: term `(n − 1)(m_max + 1) + m` is the
        mode (m, n), so that `modal_mobility(poles, residues, 2πf)` (see
        [modal_mobility][tiresweep.modal_mobility]) is `mobility(f)` (see
        [Plate.mobility][tiresweep.Plate.mobility]) with the same options
        (documentation: Model, §1 Conventions and the common modal form).

        Parameters
        ----------
        {{plate.m_max.modal_set}}
        {{plate.n_max}}
        {{basis}}
        {{drive}}
        {{resp}}

        Returns
        -------
        poles : numpy.ndarray
            `Λ_mn = ω_mn² (1 + iη_mn)`, rad²/s², complex128 of length
            `(m_max + 1) n_max`.
        residues : numpy.ndarray
            `R_mn`, 1/kg, complex128 of the same length.

        Raises
        ------
        ValueError
            A bad option, the message naming it; `m_max=inf` (a modal set is a
            finite truncation).
        {{raises.memory.set}}

        Examples
        --------
        >>> poles, residues = tiresweep.Plate().modal_set(m_max=2, n_max=3)
        >>> poles.shape
        (9,)
        """
        opts = _opts(m_max=m_max, n_max=n_max, basis=basis, drive=drive, resp=resp)
        return self._config.modal_set("plate", opts)

    @fill
    def line_map(
        self,
        freq_hz: Any,
        *,
        y_m: Optional[float] = None,
        nx: int = 1024,
        m_max: Union[int, float, str, None] = None,
        n_max: Optional[int] = None,
        basis: Optional[str] = None,
        drive: Optional[Tuple[float, float]] = None,
        backend: str = "auto",
        precision: str = "f32",
    ) -> LineMap:
        """The plate's mobility along the circumference, and its wavenumber transform.

        For every frequency, the transfer mobility from the force at `drive` to
        the responses at `x_j = j l_x / nx`, j = 0..nx − 1, at the transverse
        position `y_m`, and its transform over the circumferential wavenumber,
        as `tiresweep map line` computes them.

        Parameters
        ----------
        {{freq_hz.line}}
        y_m : float, optional
            Transverse position of the line, m, `0 <= y_m <= l_y` (default: the
            belt centre, `l_y/2`).
        {{nx.line}}
        {{plate.m_max}}
        {{plate.n_max}}
        {{basis}}
        {{drive}}
        {{backend}}
        {{precision.grouped}}

        Returns
        -------
        LineMap
            `y` and `k`, `[bins, nx]`, m/(N s); `position` x_j in m (`x_m`),
            `wavenumber` k in rad/m (`k_rad_m`); see [LineMap][tiresweep.LineMap].

        Raises
        ------
        ValueError
            A bad option, frequency, `nx` or `y_m`, the message naming it;
            `n_max=inf` (a map takes a finite number of transverse orders);
            `backend="gpu"` with `m_max=inf`; a line that is not finite, naming
            the bin.
            {{raises.grouped_f64}}
        {{raises.gpu}}
        {{raises.memory.map}}
        {{raises.freq_hz_type}}

        Notes
        -----
        {{notes.gil_map}}
        """
        f = _real_array(freq_hz, "freq_hz").reshape(-1)
        opts = _opts(m_max=m_max, n_max=n_max, basis=basis, drive=drive)
        return LineMap("plate", self._config.line_map("plate", f, y_m, nx, opts, backend, precision))

    @fill
    def surface_map(
        self,
        freq_hz: Any,
        *,
        nx: int = 256,
        ny: int = 48,
        m_max: Union[int, float, str, None] = None,
        n_max: Optional[int] = None,
        basis: Optional[str] = None,
        drive: Optional[Tuple[float, float]] = None,
        backend: str = "auto",
        precision: str = "f32",
    ) -> SurfaceMap:
        """The operating deflection shapes of the plate over the tread.

        As `tiresweep map surface` computes them: for every frequency, the transfer mobility from the force at `drive` to
        every point of the grid `x_j = j l_x / nx`, `y_l = l l_y / (ny − 1)`
        (edge to edge).

        Parameters
        ----------
        freq_hz : array_like
            Frequencies, Hz, one-dimensional, each finite and `>= 0`, each given
            once.
        nx : int, default 256
            Number of points around the circumference, `>= 1`.
        ny : int, default 48
            Number of points across the tread, `>= 2`.
        {{plate.m_max}}
        {{plate.n_max}}
        {{basis}}
        {{drive}}
        {{backend}}
        {{precision.grouped}}

        Returns
        -------
        SurfaceMap
            `y`, `[freqs, ny, nx]`, m/(N s), with the axes `freq_hz` (Hz), `y_m`
            and `x_m` (m); see [SurfaceMap][tiresweep.SurfaceMap].

        Raises
        ------
        ValueError
            A bad option, frequency, `nx` or `ny`, the message naming it; a
            frequency given twice; `n_max=inf` (a surface map takes a finite
            number of transverse orders); `backend="gpu"` with `m_max=inf`; a
            result that is not finite.
            {{raises.grouped_f64}}
        {{raises.gpu}}
        MemoryError
            Surfaces too large for this machine's memory.
        {{raises.freq_hz_type}}

        Notes
        -----
        {{notes.gil_map}}

        Examples
        --------
        >>> surf = tiresweep.Plate().surface_map([100.0, 500.0], nx=64, ny=8)
        >>> surf.y.shape  # [freqs, ny, nx]
        (2, 8, 64)
        """
        f = _real_array(freq_hz, "freq_hz").reshape(-1)
        opts = _opts(m_max=m_max, n_max=n_max, basis=basis, drive=drive)
        return SurfaceMap(self._config.surface_map(f, nx, ny, opts, backend, precision))

    @fill
    def truncation(
        self,
        freq_hz: Any,
        *,
        m: Iterable[int],
        n: Iterable[int],
        basis: Optional[str] = None,
        drive: Optional[Tuple[float, float]] = None,
        resp: Optional[Tuple[float, float]] = None,
        backend: str = "auto",
        precision: str = "f32",
    ) -> TruncationStudy:
        """A truncation study: every truncation (M, N) of a grid, and its error.

        Every (M, N) for M in `m` and N in `n` (each sorted and deduplicated),
        keeping m = 0..M and n = 1..N, in one pass over the modes of the largest,
        with its level error against the exact answer, as `tiresweep
        truncation` computes it. The reference is exact in m
        (closed form), its transverse orders doubled until its own estimated
        error is below 1 % of the smallest error in the table.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies, Hz, one-dimensional, each finite and `>= 0` (the errors
            are taken over the bins above 0 Hz).
        m : iterable of int
            The circumferential truncations M, whole numbers `>= 0`, one or more.
        n : iterable of int
            The transverse truncations N, whole numbers `>= 1`, one or more.
        {{basis}}
        {{drive}}
        {{resp}}
        {{backend}}
        {{precision.grouped}}

        Returns
        -------
        TruncationStudy
            The mobility of every truncation, `[I, J, bins]`, m/(N s), the
            reference, and the level errors (dB) overall, per octave band and
            with the static residual; see
            [TruncationStudy][tiresweep.TruncationStudy].

        Raises
        ------
        ValueError
            A bad option or frequency, an empty `m` or `n`, or N = 0, the message
            naming it.
            {{raises.grouped_f64}}
        {{raises.gpu}}
        MemoryError
            A study too large for this machine's memory.
        {{raises.freq_hz_type}}

        Notes
        -----
        The GIL is released while the study runs, and Ctrl-C stops it.

        Examples
        --------
        >>> import numpy as np
        >>> study = tiresweep.Plate().truncation(np.linspace(10, 2000, 200), m=[100, 400], n=[10, 40])
        >>> study
        TruncationStudy(m=[100, 400], n=[10, 40], bins=200, reference n = 1..640)
        >>> study.rms_db.shape  # [I, J], dB
        (2, 2)
        """
        f = _real_array(freq_hz, "freq_hz").reshape(-1)
        ms = _whole_numbers(m, "m")
        ns = _whole_numbers(n, "n")
        opts = _opts(basis=basis, drive=drive, resp=resp)
        return TruncationStudy(self._config.truncation(f, ms, ns, opts, backend, precision))

    def describe(self, **options: Any) -> Dict[str, str]:
        """The metadata of the problem a call with `options` builds.

        The model, its truncation, the drive, the response and the
        parameters, in words, as the `#` lines of the command line's CSV
        files hold them.

        Parameters
        ----------
        **options
            The options of [Plate.mobility][tiresweep.Plate.mobility]: `m_max`,
            `n_max`, `n_tol`, `basis`, `drive` and `resp` (points in m); each
            defaults as there. `backend` and `precision` are not taken.

        Returns
        -------
        dict of str to str
            `model`, `truncation`, `drive`, `response` and `params`, in words
            (positions in m, parameters in the units their keys name).

        Raises
        ------
        ValueError
            An option that is not one of the plate's, or a bad value.

        Examples
        --------
        >>> tiresweep.Plate().describe(m_max=200)["truncation"]
        'm = 0..200, n = 1..40, 8040 (m, n) pairs, basis full (cos + sin)'
        """
        return dict(self._config.describe("plate", _opts(**options)))

    @fill
    def infinite_mobility(self, freq_hz: Any, *, damped: bool = False) -> np.ndarray:
        """The point mobility of the infinite plate with these parameters, m/(N s).

        The level the finite plate tends to at high frequency (documentation:
        Model, §2.1 Infinite plate (high-frequency reference)): an infinite
        plate with the same parameters.

        Parameters
        ----------
        {{freq_hz}}
        damped : bool, default False
            Use the loss factors. Undamped, the mobility is NaN at and below the
            foundation's cut-on, `ω = sqrt(s/ρh)` in rad/s, where no wave
            propagates and it is not defined.

        Returns
        -------
        numpy.ndarray
            The mobility, m/(N s), complex128 of `freq_hz`'s shape.

        Raises
        ------
        ValueError
            A bad frequency, the message naming it.
        {{raises.freq_hz_type}}

        Examples
        --------
        >>> tiresweep.Plate().infinite_mobility([50.0, 1000.0])  # NaN below the cut-on
        array([       nan       +nanj, 0.00696346+0.00083407j])
        """
        f = _real_array(freq_hz, "freq_hz")
        return self._config.infinite_plate(f.reshape(-1), damped).reshape(f.shape)

    def infinite_bending_level(self) -> float:
        """The infinite plate's mobility in pure bending, m/(N s).

        Independent of frequency: the orthotropic plate with these bending stiffnesses and mass, without
        tension or foundation (documentation: Model, §2.1 Infinite plate
        (high-frequency reference)): `K(μ) / (4π sqrt(ρh) (B_x B_y)^{1/4})`, K
        the complete elliptic integral of the first kind, of parameter
        `μ = (1 − λ)/2`, `λ = B_xy / sqrt(B_x B_y)`.

        Returns
        -------
        float
            The mobility, m/(N s), real.

        Examples
        --------
        >>> tiresweep.Plate().infinite_bending_level()  # m/(N s)
        0.00711767...
        """
        return self._config.infinite_bending()
