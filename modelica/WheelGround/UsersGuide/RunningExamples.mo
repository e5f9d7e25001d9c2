within WheelGround.UsersGuide;
class RunningExamples "How to run the examples"
  extends WheelGround.Icons.Information;
  annotation (Documentation(info = "<html>
<p>Load <code>modelica/WheelGround/package.mo</code> (OpenModelica:
<code>loadFile(&quot;modelica/WheelGround/package.mo&quot;)</code>; Dymola: File &gt; Open) and
simulate any model of <a href=\"modelica://WheelGround.Examples\">Examples</a>: each has an
<code>experiment</code> annotation (stop time, output interval, tolerance 1e-8).</p>
<ul>
<li><code>Pendulum</code>, <code>SliderCrank</code>: components against closed-form answers.</li>
<li><code>StepClimbing16mm</code>, <code>StepClimbing16mmStalls</code>,
<code>StepClimbing8mm</code>, <code>StepClimbingRamp16mm</code>: the cart of Wilhelm et al.
(2007) at the published step heights. The run terminates when the wheel centre passes over the
step corner.</li>
<li><code>ForkliftSteadyTurn</code>: the forklift of Gracia and Tornero (2007) settling into a
steady turn.</li>
</ul>
<p>The cart starts in the static equilibrium under the preload (<code>steadyStart = true</code>, a
nonlinear initial problem; <code>th_start</code>, <code>c_start</code> are its guesses). To start
at a given state instead set <code>steadyStart = false</code>. To change the cart, extend
<code>Vehicles.StepClimbingCartStep</code> with modifiers, for example
<code>model MyCart extends WheelGround.Vehicles.StepClimbingCartStep(h = 0.012, T1 = 3.5); end MyCart;</code>.</p>
<h4>Regression data</h4>
<p>The reference results are stored as a Modelica library does, in
<code>Resources/Reference/WheelGround/Examples/&lt;Model&gt;/</code> beside the package:
<code>comparisonSignals.txt</code> lists the compared variables, one per line, and
<code>reference.csv</code> holds their trajectories. In the project repository they are written
and checked with rumoca by <code>python -m pysim modelica references</code> and
<code>python -m pysim modelica check</code>; those runs set <code>steadyStart = false</code>
explicitly, since rumoca 0.10 does not solve the steady-state initial problem of the closed
loop.</p>
</html>"));
end RunningExamples;
