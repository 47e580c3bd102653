"""The one libcosim log line the tests accept, and how it is recognised.

FMI Library (which libcosim uses to read modelDescription.xml) wrongly wants a
start value on the independent variable (time): FMI 2.0 section 2.2.7 forbids
one there. It reports this as two lines, e.g.

    [info]    [FMI Library: FMI2XML] [Line:227] Detected during parsing:
    [error]   [FMI Library: FMI2XML] Start attribute is required for this causality, variability and
              initial combination   (one line in the log)

and libcosim parses the file twice, so the pair appears twice. Only an error
whose preceding line points into the independent variable's element is
dropped; the same message about any other variable is a real error.
"""

import re
import zipfile

from lxml import etree

SPURIOUS = "Start attribute is required for this causality, variability and initial combination"
_LOCATION = re.compile(r"\[Line:(\d+)\] Detected during parsing:")


def independent_variable_lines(fmu_path):
    """Source lines of modelDescription.xml inside causality="independent" variables."""
    with zipfile.ZipFile(fmu_path) as z:
        root = etree.fromstring(z.read("modelDescription.xml"))
    lines = set()
    for sv in root.iterfind("ModelVariables/ScalarVariable[@causality='independent']"):
        lines.update(el.sourceline for el in sv.iter())
    return lines


def drop_spurious_time_start_errors(log, fmu_path):
    """log without the spurious start-attribute errors about the time variable."""
    allowed_lines = independent_variable_lines(fmu_path)
    kept, previous = [], ""
    for line in log.splitlines():
        location = _LOCATION.search(previous)
        if SPURIOUS in line and location and int(location.group(1)) in allowed_lines:
            previous = line
            continue
        kept.append(line)
        previous = line
    return "\n".join(kept)


_ENUMERATION_IGNORED = re.compile(
    r"\[warning\] FMI 2\.0 Enumeration variable type not supported, variable with name (\S+) will be ignored"
)


def drop_enumeration_warnings(log):
    """(log without libcosim's 'Enumeration ... not supported' warnings, the names they named).

    libcosim 0.11 does not support FMI 2.0 Enumeration variables and ignores
    them; the FMU's `mount` and `mre.parameterSet` are Enumerations by the
    interface contract, so OSP users get their defaults. The caller checks
    that exactly those variables were named, so nothing else can hide here.
    """
    kept, names = [], []
    for line in log.splitlines():
        match = _ENUMERATION_IGNORED.search(line)
        if match:
            names.append(match.group(1))
        else:
            kept.append(line)
    return "\n".join(kept), names
