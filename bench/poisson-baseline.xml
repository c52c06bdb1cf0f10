<!-- The Poisson baseline runs MueLu's own smoothed-aggregation defaults, not the lattice's
     tuned ones (drop tolerance, unfiltered and partly unsmoothed prolongators, Chebyshev
     degree 3), which are meant for stiff particles in a soft matrix and slow a plain
     Laplacian down: otherwise the per-DOF ratio would be measured against a weaker baseline. -->
<ParameterList name="forcechain">
  <ParameterList name="MueLu">
    <Parameter name="aggregation: drop tol" type="double" value="0.0"/>
    <Parameter name="aggregation: preserve Dirichlet points" type="bool" value="false"/>
    <Parameter name="sa: use filtered matrix" type="bool" value="true"/>
    <ParameterList name="smoother: params">
      <Parameter name="chebyshev: degree" type="int" value="2"/>
    </ParameterList>
    <ParameterList name="level 1"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 2"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 3"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 4"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 5"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 6"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 7"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 8"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 9"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
  </ParameterList>
</ParameterList>
