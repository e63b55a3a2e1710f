"""Bad inputs of the reach planner's submovement edges: the error names the offending value."""

import pytest

from cpnet_lab.errors import InputError
from cpnet_lab.synthetic.plan import plan_reach


@pytest.mark.parametrize("submovements, fragment", [
    ("0.3,0.3", "submovements must be a sequence"),
    (((0.3,),), r"submovement \(0.3,\)"),
    (((1.2, 0.3),), r"submovement \(1.2, 0.3\)"),
    (((0.3, -0.1),), r"submovement \(0.3, -0.1\)"),
    (((0.3, "0.3"),), r"submovement \(0.3, '0.3'\)"),
    (((True, 0.3),), r"submovement \(True, 0.3\)"),
])
def test_bad_submovements(submovements, fragment):
    with pytest.raises(InputError, match=fragment):
        plan_reach("000000111", submovements=submovements)


@pytest.mark.parametrize("robust_margin", [True, "0.01", -0.001, 0.5])
def test_bad_robust_margin(robust_margin):
    with pytest.raises(InputError, match=r"robust_margin .*" + repr(robust_margin).replace(".", r"\.")[:4]):
        plan_reach("000000111", robust_margin=robust_margin)
