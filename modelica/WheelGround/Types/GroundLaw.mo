within WheelGround.Types;
type GroundLaw = enumeration(
    penetration "k delta + d der(delta) while delta > 0 (Wilhelm et al. 2007; can pull just before lift-off)",
    clipped "spring k delta, damper force clipped to +-k delta (as Modelica.Mechanics.Translational.Components.ElastoGap): never pulls")
  "Normal force law of a unilateral spring-damper contact"
  annotation (Documentation(info = "<html>
<p><code>penetration</code>: the law of the paper, decided by penetration alone. When the
contact opens quickly the damper term can make the force negative (the ground pulls the tyre) and
at touch-down it jumps to <code>d der(delta)</code>.</p>
<p><code>clipped</code>: as the ElastoGap of the Modelica Standard Library the damper force is
limited to the magnitude of the spring force, so the contact force lies between 0 and
<code>2 k delta</code>: it never pulls and is continuous at touch-down and lift-off.</p>
</html>"));
